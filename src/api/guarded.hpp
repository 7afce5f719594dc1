// The thread-local last-error message of the C API and the try/catch around every entry point.
#pragma once

#include "core/error.hpp"

#include <new>

namespace mdn {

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

} // namespace mdn
