// A small tokenizer for the text mesh formats: whitespace-separated tokens with their line
// numbers, '#' comments, and number parsing that accepts exactly what strtod would (via
// std::from_chars) and rejects trailing garbage. Internal to the mesh parsers.
#pragma once

#include <charconv>
#include <cstdint>
#include <string>
#include <string_view>

namespace avis {

class TextScanner {
public:
    explicit TextScanner(std::string_view text, bool hash_comments = true)
        : s_(text), comments_(hash_comments) {}

    // Next token anywhere ahead (skips newlines and comments); false at the end of the text.
    bool next(std::string_view& tok) { return scan(tok, true); }
    // Next token on the current line only; false at the end of the line.
    bool next_on_line(std::string_view& tok) { return scan(tok, false); }
    // Skips the rest of the current line (including its newline).
    void skip_line() {
        while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
        if (pos_ < s_.size()) {
            ++pos_;
            ++line_;
        }
    }
    // The next token (anywhere ahead, or on the current line only) as a number of type T:
    // 1 when it is one (tok is the token), 0 when there is no token, -1 when the token is not a
    // whole number (tok is the token, the scanner is after it). The same as next / next_on_line
    // followed by parse_double / parse_int, parsing in place without scanning the token twice.
    template <class T>
    int number(T& out, std::string_view& tok, bool cross_lines) {
        skip_space(cross_lines);
        if (pos_ >= s_.size() || s_[pos_] == '\n') return 0;
        const size_t b = pos_;
        const char* first = s_.data() + b + (s_[b] == '+');
        const char* last = s_.data() + s_.size();
        const auto [p, ec] = std::from_chars(first, last, out);
        if (ec == std::errc() && p != first && (p == last || delimiter(*p))) {
            pos_ = size_t(p - s_.data());
            tok = s_.substr(b, pos_ - b);
            tok_line_ = line_;
            return 1;
        }
        scan(tok, cross_lines);
        return -1;
    }
    bool at_end() {
        skip_space(true);
        return pos_ >= s_.size();
    }
    int line() const { return tok_line_; }    // line of the last token returned
    int cur_line() const { return line_; }    // line the scanner is on now
    size_t pos() const { return pos_; }
    size_t remaining() const { return s_.size() - pos_; }

private:
    bool delimiter(char c) const {
        return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v' || (comments_ && c == '#');
    }
    void skip_space(bool cross_lines) {
        while (pos_ < s_.size()) {
            const char c = s_[pos_];
            if (c == '\n') {
                if (!cross_lines) return;
                ++line_;
                ++pos_;
            } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
                ++pos_;
            } else if (comments_ && c == '#') {
                while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
            } else {
                return;
            }
        }
    }
    bool scan(std::string_view& tok, bool cross_lines) {
        skip_space(cross_lines);
        if (pos_ >= s_.size() || s_[pos_] == '\n') return false;
        const size_t b = pos_;
        while (pos_ < s_.size()) {
            const char c = s_[pos_];
            if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v') break;
            if (comments_ && c == '#') break;
            ++pos_;
        }
        tok = s_.substr(b, pos_ - b);
        tok_line_ = line_;
        return true;
    }

    std::string_view s_;
    bool comments_;
    size_t pos_ = 0;
    int line_ = 1, tok_line_ = 1;
};

// A whole token as a double (decimal or hex float, "nan", "inf"; a leading '+' is allowed).
inline bool parse_double(std::string_view t, double& out) {
    if (!t.empty() && t[0] == '+') t.remove_prefix(1);
    if (t.empty()) return false;
    auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), out);
    return ec == std::errc() && p == t.data() + t.size();
}

// A whole token as a 64-bit integer.
inline bool parse_int(std::string_view t, int64_t& out) {
    if (!t.empty() && t[0] == '+') t.remove_prefix(1);
    if (t.empty()) return false;
    auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), out);
    return ec == std::errc() && p == t.data() + t.size();
}

inline std::string quoted(std::string_view t) {
    std::string s(t.substr(0, 40));
    for (char& c : s)
        if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
    return "'" + s + (t.size() > 40 ? "...'" : "'");
}

}  // namespace avis
