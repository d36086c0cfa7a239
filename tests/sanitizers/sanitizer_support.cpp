// Linked into every executable of the sanitized build (AOAS_SANITIZE, CMakeLists.txt): the
// sanitizers' default options, and Mesa's software GL driver kept loaded until exit.
//
// Every process that makes an EGL context gets two 56-byte blocks from Mesa's swrast_dri.so
// that Mesa never frees, and Mesa unloads the driver at eglTerminate, before LeakSanitizer
// looks at exit: the frames then belong to no module and no suppression can name them. Loading
// the driver once more with RTLD_NODELETE keeps it mapped, so lsan.supp's one line
// (leak:swrast_dri.so: allocations made inside Mesa's driver) matches them, and only them: a
// leak of the project's own code has no driver frame in its allocation stack and is reported.
#include <dlfcn.h>

namespace {

__attribute__((constructor)) void keepMesaDriverLoaded() {
#ifdef AOAS_MESA_DRIVER
  // The megadriver: swrast, kms_swrast, ... are one file (hard links), one object once loaded.
  dlopen(AOAS_MESA_DRIVER, RTLD_LAZY | RTLD_NODELETE);
#endif
}

}  // namespace

extern "C" {
// Any report fails the process (and so the test): UBSan stops at the first, ASan and LSan exit
// non-zero; the suppressions name Mesa's driver only.
//
// intercept_tls_get_addr=0: up to LLVM 16 and GCC 13 (Debian 12 has clang 14), the runtime's
// __tls_get_addr interceptor takes a dynamic TLS block that starts 16 bytes past a page
// boundary for one with a pre-2.25 glibc header and reads the two words before it as the
// block's bounds. Since glibc 2.25 there is no such header: a malloc'd block (Mesa's driver,
// dlopen'd, has dynamic TLS in every thread that makes GL calls) lands there by chance, and
// LeakSanitizer's tracer segfaults at exit ("Tracer caught signal 11", no leak reported). CI
// failed so, one run in several, on `aoas sample --backend gpu`. Without the interceptor the
// blocks are ordinary heap blocks reached from the thread's DTV, so what they point to is
// still seen as reachable.
const char* __asan_default_options() {
  return "detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:intercept_tls_get_addr=0";
}
const char* __lsan_default_options() { return "suppressions=" AOAS_LSAN_SUPPRESSIONS ":print_suppressions=0"; }
const char* __ubsan_default_options() { return "halt_on_error=1:print_stacktrace=1"; }
}
