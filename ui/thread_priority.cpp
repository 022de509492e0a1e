#include "ui/thread_priority.h"

#if defined(__linux__)
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace ptcr::ui {

void lower_this_thread_priority(int nice) {
#if defined(__linux__)
    // On Linux, nice is per thread: PRIO_PROCESS with a thread id sets that thread's value.
    if (nice > 0) static_cast<void>(setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), nice));
#else
    static_cast<void>(nice);
#endif
}

}  // namespace ptcr::ui
