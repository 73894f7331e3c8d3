// What may go into the make fragment (preset.mk) that edpreset writes and the Makefile includes.
//
// Make expands `$(...)` and `$$`, starts comments at `#`, treats `%`, `:`, `=`, `;` and `\` as
// syntax and splits words at blanks; a value from a preset that held any of them could run shell
// commands (`$(shell ...)`) or rewrite the fragment. Instead of escaping for make and for every
// shell recipe the value later reaches, every string is held to a small alphabet that means
// nothing to either, and refused otherwise.
#pragma once

#include <string>
#include <vector>

namespace preset {

// The alphabet of names (runs, sweeps, figures, values in run names): letters, digits, . _ + -,
// starting with a letter or a digit.
bool is_safe_name(const std::string& text);
// The alphabet of paths: a name's, and '/'.
bool is_safe_path(const std::string& text);

// `text` shown in a one-line message: control characters as \n, \t or \xNN.
std::string printable(const std::string& text);

// Throw PresetError naming `file`, `key`, the offending value and the allowed characters.
// `what` names the role of the value ("run name", "base").
void require_safe_name(const std::string& file, const std::string& key, const std::string& what,
                       const std::string& value);
// A part of a name (a sweep's label, a value in a run name): a name's characters, any first one.
void require_name_chars(const std::string& file, const std::string& key, const std::string& what,
                        const std::string& value);
void require_safe_path(const std::string& file, const std::string& key, const std::string& what,
                       const std::string& value);
// A path written in a preset (base): safe characters, relative, and without a component that is
// empty, "..", or begins with '-'.
void require_safe_relative_path(const std::string& file, const std::string& key, const std::string& value);

// The text of a make fragment, built from `VARIABLE := word word ...` lines. Each word and each
// variable name is checked again here, so that nothing unchecked can reach the fragment even if
// a caller forgot: a failure names the variable.
class MakeFragment {
public:
    void comment(const std::string& text);
    void assign(const std::string& variable, const std::vector<std::string>& words);
    void assign(const std::string& variable, const std::string& word);
    // `VARIABLE := low:high`, a window as edstat's --window reads it.
    void assign_range(const std::string& variable, const std::string& low, const std::string& high);
    const std::string& text() const { return text_; }

private:
    std::string text_;
};

}  // namespace preset
