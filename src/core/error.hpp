// The library's one exception type. Thrown anywhere inside the library; the C entry points
// (api/guarded.hpp) turn it into a status code plus the thread-local message. Never crosses the
// ABI.
#pragma once

#include <meshdenoise/meshdenoise.h>

#include <stdexcept>
#include <string>

namespace mdn {

class Error : public std::runtime_error {
public:
    Error(mdn_status status, const std::string &message)
        : std::runtime_error(message), status_(status) {}
    mdn_status status() const noexcept { return status_; }

private:
    mdn_status status_;
};

// Throws MDN_ERROR_INVALID_ARGUMENT naming the argument when pointer is NULL.
inline void require_not_null(const void *pointer, const char *what) {
    if (pointer == nullptr) throw Error(MDN_ERROR_INVALID_ARGUMENT, std::string(what) + " is NULL");
}

} // namespace mdn
