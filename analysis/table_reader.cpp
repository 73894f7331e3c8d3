#include "table_reader.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>

#include "run_data.hpp"

namespace analysis {

bool parse_number(const std::string& field, double& value) {
    if (field.empty()) return false;
    const char* first = field.data();
    const char* last = field.data() + field.size();
    if (*first == '+') ++first;  // from_chars takes no '+'
    const auto [end, error] = std::from_chars(first, last, value);
    return error == std::errc() && end == last;
}

namespace {

std::vector<std::string> split_tabs(const std::string& line) {
    std::vector<std::string> fields;
    std::size_t start = 0;
    while (true) {
        const std::size_t tab = line.find('\t', start);
        fields.push_back(line.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
        if (tab == std::string::npos) return fields;
        start = tab + 1;
    }
}

std::string where(const std::string& path, int line) { return path + ", line " + std::to_string(line); }

// The header row: names, none of which may be a number (a table without one starts with data).
std::vector<std::string> header_names(const std::string& text, const std::string& path, int line) {
    std::vector<std::string> names = split_tabs(text);
    for (const std::string& name : names) {
        double number = 0.0;
        if (name.empty() || parse_number(name, number))
            throw InputError(where(path, line) + ": expected the header row of column names, found '" + text +
                             "' (a table from an older edstat? make it again)");
    }
    return names;
}

// A column is text (run names, plane labels) when none of its fields is a number; a column that
// mixes numbers and text is damaged, and the first text field in it is named.
void check_columns_are_uniform(const ReadTable& table) {
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
        std::size_t numbers = 0;
        for (const auto& row : table.is_text) numbers += row[c] ? 0 : 1;
        if (numbers == 0 || numbers == table.rows.size()) continue;
        for (std::size_t r = 0; r < table.rows.size(); ++r)
            if (table.is_text[r][c])
                throw InputError(where(table.path, table.lines[r]) + ": column '" + table.columns[c] +
                                 "' holds a field that is not a number");
    }
}

}  // namespace

ReadTable read_table(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path + ": cannot read the table");
    const std::string content{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    if (in.bad()) throw InputError(path + ": cannot read the table (an I/O error)");
    ReadTable table;
    table.path = path;
    bool have_header = false;
    int line = 0;
    for (std::size_t start = 0; start < content.size(); ++line) {
        const std::size_t end = content.find('\n', start);
        if (end == std::string::npos)
            throw InputError(where(path, line + 1) + ": the last line does not end (a truncated table)");
        std::string text = content.substr(start, end - start);
        start = end + 1;
        if (!text.empty() && text.back() == '\r') text.pop_back();
        if (text.empty() || text[0] == '#') continue;
        if (!have_header) {
            table.columns = header_names(text, path, line + 1);
            have_header = true;
            continue;
        }
        const std::vector<std::string> fields = split_tabs(text);
        if (fields.size() != table.columns.size())
            throw InputError(where(path, line + 1) + ": " + std::to_string(fields.size()) + " fields, the header row names " +
                             std::to_string(table.columns.size()) + " columns (a truncated or damaged table)");
        std::vector<double> row(fields.size());
        std::vector<bool> text_fields(fields.size());
        for (std::size_t k = 0; k < fields.size(); ++k)
            if (!parse_number(fields[k], row[k])) {
                row[k] = std::nan("");
                text_fields[k] = true;
            }
        table.rows.push_back(std::move(row));
        table.is_text.push_back(std::move(text_fields));
        table.lines.push_back(line + 1);
    }
    if (!have_header) throw InputError(path + ": an empty table (no header row of column names)");
    if (table.rows.empty()) throw InputError(path + ": an empty table (a header row and no rows)");
    check_columns_are_uniform(table);
    return table;
}

std::vector<double> ReadTable::column(const std::string& name) const {
    for (std::size_t c = 0; c < columns.size(); ++c) {
        if (columns[c] != name) continue;
        std::vector<double> values;
        for (std::size_t r = 0; r < rows.size(); ++r) {
            if (is_text[r][c])
                throw InputError(where(path, lines[r]) + ": column '" + name + "' holds a field that is not a number");
            values.push_back(rows[r][c]);
        }
        return values;
    }
    std::string known;
    for (const auto& c : columns) known += (known.empty() ? "" : ", ") + c;
    throw InputError(path + ": no column '" + name + "'; the columns are " + known);
}

}  // namespace analysis
