// Errors as values: the library never prints or exits; only cli/ does.
#pragma once

#include <string>
#include <utility>
#include <variant>

namespace avis {

// What went wrong and where: `file:line: message` (line 0 = no line).
struct Error {
    std::string file;
    int line = 0;
    std::string message;

    std::string what() const {
        std::string s = file;
        if (line > 0) {
            s += ':';
            s += std::to_string(line);
        }
        if (!s.empty()) s += ": ";
        s += message;
        return s;
    }
};

// A value or an Error (std::expected is C++23; this is the small part of it avis needs).
template <class T>
class Result {
public:
    Result(T value) : v_(std::move(value)) {}
    Result(Error error) : v_(std::move(error)) {}

    bool ok() const { return v_.index() == 0; }
    explicit operator bool() const { return ok(); }
    T& value() & { return std::get<0>(v_); }
    const T& value() const& { return std::get<0>(v_); }
    T&& value() && { return std::get<0>(std::move(v_)); }
    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }
    const Error& error() const { return std::get<1>(v_); }

private:
    std::variant<T, Error> v_;
};

// Result<void>.
struct Ok {};
using Status = Result<Ok>;

}  // namespace avis
