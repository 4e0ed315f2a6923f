// error.h: the one exception type the library throws; tools turn it into a message and an exit
// code.
#pragma once
#include <stdexcept>
#include <string>

namespace rt {

// Radiance's error classes: user errors exit 1, system errors 2, internal errors 3.
enum class ErrorKind { User = 1, System = 2, Internal = 3 };

class Error : public std::runtime_error {
  public:
    Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
    ErrorKind kind() const { return kind_; }
    int exit_code() const { return static_cast<int>(kind_); }

  private:
    ErrorKind kind_;
};

// "file:line: what" for a user error at a place in an input file.
inline Error user_error(const std::string& file, int line, const std::string& what) {
    return Error(ErrorKind::User, file + ":" + std::to_string(line) + ": " + what);
}
inline Error user_error(const std::string& what) {
    return Error(ErrorKind::User, what);
}
// A system error appends the system's reason (strerror(errno)).
Error system_error(const std::string& what);

// A message as it may go to a terminal: control characters and bytes that are not UTF-8 written
// as C escapes (\r, \t, \x01, \xff), so that a scene's binary bytes or a stray carriage return
// cannot garble or hide it. Newlines are kept where keep_newlines (a usage text's lines).
// Printable text is left as it is, so escaping twice changes nothing.
std::string printable(const std::string& message, bool keep_newlines = false);

} // namespace rt
