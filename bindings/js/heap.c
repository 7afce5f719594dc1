/* The module's heap in use, for the package's tests (no growth over repeated runs). */
#include <malloc.h>
#include <stddef.h>

size_t mdnjs_heap_in_use(void);

size_t mdnjs_heap_in_use(void) {
    struct mallinfo info = mallinfo();
    return (size_t)info.uordblks;
}
