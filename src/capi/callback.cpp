// The frame every host callback but the error callback is called from (see callback.rs): a C++
// host may throw from a filter or a monitor, Rust cannot catch a C++ exception, and one that
// unwound through kdrt would leave a traversal or a commit half done. Here it is caught, its
// message kept, and kdrt reports it as KDRT_ERROR_UNKNOWN, as Embree does.

#include <cstddef>
#include <cstring>
#include <exception>

namespace {

// The message of an exception that is not a std::exception, Embree's words for it.
const char UNKNOWN_EXCEPTION[] = "unknown exception caught";

// Copies `text`, cut to fit and NUL-terminated, into `message` of `capacity` bytes (at least 1).
void keep(const char* text, char* message, std::size_t capacity) {
  std::size_t length = std::strlen(text);
  if (length >= capacity) {
    length = capacity - 1;
  }
  std::memcpy(message, text, length);
  message[length] = '\0';
}

}  // namespace

// Calls `call(data)`: 0 when it returns, 1 when it throws, with the exception's message in
// `message` (`capacity` bytes, at least 1). Never throws.
extern "C" int kdrt_call_catching(void (*call)(void*), void* data, char* message, std::size_t capacity) noexcept {
  try {
    call(data);
    return 0;
  } catch (const std::exception& exception) {
    const char* what = exception.what();
    keep(what != nullptr ? what : UNKNOWN_EXCEPTION, message, capacity);
  } catch (...) {
    keep(UNKNOWN_EXCEPTION, message, capacity);
  }
  return 1;
}
