#include "api/guarded.hpp"

#include <cstring>

namespace mdn {
namespace {
thread_local char last_error_message[1024] = "";
}

void set_last_error(const char *message) noexcept {
    std::strncpy(last_error_message, message, sizeof last_error_message - 1);
    last_error_message[sizeof last_error_message - 1] = '\0';
}

} // namespace mdn

extern "C" const char *mdn_last_error(void) { return mdn::last_error_message; }
