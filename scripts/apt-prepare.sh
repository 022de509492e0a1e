# Sourced by the scripts that install Debian packages (install-deps.sh, peer-cycles.sh).
# apt_prepare HINT PACKAGE...: checks that apt-get exists (else prints "error: HINT" and exits),
# sets SUDO to "" when root or "sudo" otherwise (exits when neither can install PACKAGE...), and
# makes apt-get non-interactive. Then: $SUDO apt-get install ...
apt_prepare() {
  local hint=$1
  shift
  if ! command -v apt-get >/dev/null; then
    echo "error: $hint" >&2
    exit 1
  fi
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null; then SUDO="sudo"; else
      echo "error: need root or sudo to install: $*" >&2; exit 1
    fi
  fi
  export DEBIAN_FRONTEND=noninteractive
}
