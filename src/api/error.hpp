// Internal error type and the thread-local last-error message of the C API.
#pragma once

#include <meshdenoise/meshdenoise.h>

#include <stdexcept>
#include <string>

namespace mdn {

// Thrown anywhere inside the library; the C entry points turn it into a status code plus the
// thread-local message. Never crosses the ABI.
class Error : public std::runtime_error {
public:
    Error(mdn_status status, const std::string &message)
        : std::runtime_error(message), status_(status) {}
    mdn_status status() const noexcept { return status_; }

private:
    mdn_status status_;
};

// Stores a message for mdn_last_error(). Does not allocate (fixed thread-local buffer, long
// messages are truncated), so it is safe while handling std::bad_alloc.
void set_last_error(const char *message) noexcept;

// Runs body and maps every exception to a status, recording the message. The one try/catch
// that wraps every fallible entry point.
template <class Body> mdn_status guarded(Body &&body) noexcept {
    try {
        body();
        return MDN_OK;
    } catch (const Error &e) {
        set_last_error(e.what());
        return e.status();
    } catch (const std::bad_alloc &) {
        set_last_error("out of memory");
        return MDN_ERROR_OUT_OF_MEMORY;
    } catch (const std::exception &e) {
        set_last_error(e.what());
        return MDN_ERROR_INTERNAL;
    } catch (...) {
        set_last_error("unknown internal error");
        return MDN_ERROR_INTERNAL;
    }
}

// Throws MDN_ERROR_INVALID_ARGUMENT naming the argument when pointer is NULL.
inline void require_not_null(const void *pointer, const char *what) {
    if (pointer == nullptr)
        throw Error(MDN_ERROR_INVALID_ARGUMENT, std::string(what) + " is NULL");
}

} // namespace mdn
