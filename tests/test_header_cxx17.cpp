// The public header must compile cleanly as C++17 with -pedantic -Werror.
#include <meshdenoise/meshdenoise.h>

static_assert(MDN_OK == 0 && MDN_ERROR_INTERNAL == 6, "frozen status values");
static_assert(MDN_METHOD_GRADIENT_NLM == 0 && MDN_METHOD_LAPLACIAN == 4, "frozen method values");
