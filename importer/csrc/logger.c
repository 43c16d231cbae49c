/* The fmi2CallbackLogger of the importer: printf-style, so it is written in C.
 * It formats `message` with its variadic arguments into a stack buffer (falling back to a heap
 * buffer from C malloc for long messages, never the Rust allocator) and passes the text on to
 * `importer_log_record`, implemented in Rust, which stores it in the per-instance log reached
 * through componentEnvironment. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <stddef.h>
#include <string.h>

extern void importer_log_record(void *env, const char *instance_name, int status,
                                const char *category, const char *text, size_t len);

void importer_logger(void *env, const char *instance_name, int status, const char *category,
                     const char *message, ...) {
    char stack_buf[2048];
    va_list ap;
    int n;
    if (message == NULL) {
        importer_log_record(env, instance_name, status, category, NULL, 0);
        return;
    }
    va_start(ap, message);
    n = vsnprintf(stack_buf, sizeof stack_buf, message, ap);
    va_end(ap);
    if (n < 0) {
        importer_log_record(env, instance_name, status, category, message, strlen(message));
        return;
    }
    if ((size_t)n < sizeof stack_buf) {
        importer_log_record(env, instance_name, status, category, stack_buf, (size_t)n);
        return;
    }
    {
        char *heap = (char *)malloc((size_t)n + 1);
        if (heap == NULL) {
            importer_log_record(env, instance_name, status, category, stack_buf, sizeof stack_buf - 1);
            return;
        }
        va_start(ap, message);
        vsnprintf(heap, (size_t)n + 1, message, ap);
        va_end(ap);
        importer_log_record(env, instance_name, status, category, heap, (size_t)n);
        free(heap);
    }
}

/* Records every stepFinished call (asynchronous doStep; not expected from a synchronous FMU). */
extern void importer_step_finished_record(void *env, int status);
void importer_step_finished(void *env, int status) { importer_step_finished_record(env, status); }
