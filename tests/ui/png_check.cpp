// png_check FILE WIDTH HEIGHT [color R G B TOL MIN MAX]: exits 0 when FILE is a PNG of that
// size that is not uniform (some pixels differ by more than 8 levels). With `color`, also
// counts the pixels within TOL levels (every channel) of R G B and fails unless the count is in
// [MIN, MAX]. Used by the viewer screenshot, drop and outline tests.
#include <stb_image.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

int main(int argc, char** argv) {
    const bool color = argc == 11 && std::strcmp(argv[4], "color") == 0;
    if (argc != 4 && !color) {
        std::fprintf(stderr, "usage: png_check FILE WIDTH HEIGHT [color R G B TOL MIN MAX]\n");
        return 2;
    }
    int w = 0, h = 0, n = 0;
    unsigned char* p = stbi_load(argv[1], &w, &h, &n, 3);
    if (!p) {
        std::fprintf(stderr, "FAIL: %s: cannot read PNG\n", argv[1]);
        return 1;
    }
    int ew = std::atoi(argv[2]), eh = std::atoi(argv[3]);
    int want[3] = {0, 0, 0}, tol = 0;
    long lo_count = 0, hi_count = 0, count = 0;
    if (color) {
        for (int c = 0; c < 3; ++c) want[c] = std::atoi(argv[5 + c]);
        tol = std::atoi(argv[8]);
        lo_count = std::atol(argv[9]);
        hi_count = std::atol(argv[10]);
    }
    int lo[3] = {255, 255, 255}, hi[3] = {0, 0, 0};
    for (long i = 0; i < static_cast<long>(w) * h; ++i) {
        bool near = true;
        for (int c = 0; c < 3; ++c) {
            int v = p[3 * i + c];
            lo[c] = v < lo[c] ? v : lo[c];
            hi[c] = v > hi[c] ? v : hi[c];
            near = near && std::abs(v - want[c]) <= tol;
        }
        count += near;
    }
    stbi_image_free(p);
    int range = 0;
    for (int c = 0; c < 3; ++c) range = hi[c] - lo[c] > range ? hi[c] - lo[c] : range;
    std::printf("%s: %dx%d, value range %d", argv[1], w, h, range);
    if (color) std::printf(", %ld pixels near (%d, %d, %d)", count, want[0], want[1], want[2]);
    std::printf("\n");
    if (w != ew || h != eh) {
        std::fprintf(stderr, "FAIL: expected %dx%d\n", ew, eh);
        return 1;
    }
    if (range <= 8) {
        std::fprintf(stderr, "FAIL: the image is uniform\n");
        return 1;
    }
    if (color && (count < lo_count || count > hi_count)) {
        std::fprintf(stderr, "FAIL: expected between %ld and %ld such pixels\n", lo_count, hi_count);
        return 1;
    }
    return 0;
}
