/* FMI 2.0 logger callback for the cosim master.
 *
 * fmi2CallbackLogger is variadic (printf-style), which stable Rust cannot define. This shim
 * formats the message with vsnprintf and hands the finished text to the Rust sink
 * cosim_log_sink (src/import/mod.rs). It also provides the memory callbacks (calloc/free). */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

extern void cosim_log_sink(void *env, const char *instance, int status, const char *category,
                           const char *message);

void cosim_fmi2_logger(void *env, const char *instance, int status, const char *category,
                       const char *message, ...) {
    char buf[4096];
    va_list ap;
    if (message == NULL) {
        cosim_log_sink(env, instance, status, category, "(null message)");
        return;
    }
    va_start(ap, message);
    int n = vsnprintf(buf, sizeof buf, message, ap);
    va_end(ap);
    if (n < 0) {
        cosim_log_sink(env, instance, status, category, message);
        return;
    }
    if ((size_t)n >= sizeof buf) {
        char *big = (char *)malloc((size_t)n + 1);
        if (big != NULL) {
            va_start(ap, message);
            vsnprintf(big, (size_t)n + 1, message, ap);
            va_end(ap);
            cosim_log_sink(env, instance, status, category, big);
            free(big);
            return;
        }
    }
    cosim_log_sink(env, instance, status, category, buf);
}

void *cosim_fmi2_calloc(size_t nobj, size_t size) { return calloc(nobj, size); }

void cosim_fmi2_free(void *obj) { free(obj); }
