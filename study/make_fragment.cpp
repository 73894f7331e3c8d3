#include "make_fragment.hpp"

#include <algorithm>
#include <cstdio>

#include "preset_error.hpp"

namespace preset {

namespace {

constexpr const char* name_alphabet = "letters, digits and . _ + - (starting with a letter or a digit)";
constexpr const char* part_alphabet = "letters, digits and . _ + -";
constexpr const char* path_alphabet = "letters, digits and . _ + - /";

bool is_letter_or_digit(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
}

bool is_name_char(char c) { return is_letter_or_digit(c) || c == '.' || c == '_' || c == '+' || c == '-'; }

// The components of a path between its slashes (an empty one for "a//b", a leading or trailing '/').
std::vector<std::string> components(const std::string& path) {
    std::vector<std::string> parts(1);
    for (const char c : path) {
        if (c == '/')
            parts.emplace_back();
        else
            parts.back() += c;
    }
    return parts;
}

void check_variable(const std::string& variable) {
    if (!is_safe_name(variable)) throw PresetError("make variable '" + printable(variable) + "' is not a safe name");
}

void check_word(const std::string& variable, const std::string& word) {
    if (!is_safe_path(word)) throw PresetError(variable + ": '" + printable(word) + "' may hold only " + path_alphabet);
}

[[noreturn]] void refuse(const std::string& file, const std::string& key, const std::string& what,
                         const std::string& value, const std::string& rule) {
    throw PresetError(file + ": " + key + ": " + what + " '" + printable(value) + "' is refused: it may hold only " +
                      rule + ", so that it cannot change the make fragment or run a command");
}

}  // namespace

bool is_safe_name(const std::string& text) {
    if (text.empty() || !is_letter_or_digit(text.front())) return false;
    for (const char c : text)
        if (!is_name_char(c)) return false;
    return true;
}

bool is_safe_path(const std::string& text) {
    if (text.empty()) return false;
    for (const char c : text)
        if (!is_name_char(c) && c != '/') return false;
    return true;
}

std::string printable(const std::string& text) {
    std::string out;
    for (const char c : text) {
        const auto byte = static_cast<unsigned char>(c);
        if (c == '\n')
            out += "\\n";
        else if (c == '\t')
            out += "\\t";
        else if (byte < 0x20 || byte == 0x7f) {
            char hex[8];
            std::snprintf(hex, sizeof hex, "\\x%02x", byte);
            out += hex;
        } else
            out += c;
    }
    return out;
}

void require_safe_name(const std::string& file, const std::string& key, const std::string& what,
                       const std::string& value) {
    if (!is_safe_name(value)) refuse(file, key, what, value, name_alphabet);
}

void require_name_chars(const std::string& file, const std::string& key, const std::string& what,
                        const std::string& value) {
    if (value.empty() || !std::all_of(value.begin(), value.end(), is_name_char))
        refuse(file, key, what, value, part_alphabet);
}

void require_safe_path(const std::string& file, const std::string& key, const std::string& what,
                       const std::string& value) {
    if (!is_safe_path(value)) refuse(file, key, what, value, path_alphabet);
}

void require_safe_relative_path(const std::string& file, const std::string& key, const std::string& value) {
    const std::string rule = std::string(path_alphabet) +
                             ", relative, with no empty or '..' component and none starting with '-'";
    if (!is_safe_path(value)) refuse(file, key, "path", value, rule);
    for (const std::string& part : components(value))
        if (part.empty() || part == ".." || part.front() == '-') refuse(file, key, "path", value, rule);
}

void MakeFragment::comment(const std::string& text) {
    for (const char c : text)
        if (static_cast<unsigned char>(c) < 0x20 || c == '\\')
            throw PresetError("make fragment comment '" + printable(text) + "' holds a line break or a backslash");
    text_ += "# " + text + "\n";
}

void MakeFragment::assign(const std::string& variable, const std::vector<std::string>& words) {
    check_variable(variable);
    std::string line = variable + " :=";
    if (words.empty()) line += ' ';
    for (const std::string& word : words) {
        check_word(variable, word);
        line += ' ' + word;
    }
    text_ += line + "\n";
}

void MakeFragment::assign(const std::string& variable, const std::string& word) {
    assign(variable, word.empty() ? std::vector<std::string>{} : std::vector<std::string>{word});
}

void MakeFragment::assign_range(const std::string& variable, const std::string& low, const std::string& high) {
    check_variable(variable);
    check_word(variable, low);
    check_word(variable, high);
    text_ += variable + " := " + low + ":" + high + "\n";
}

}  // namespace preset
