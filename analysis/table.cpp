#include "table.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>

#include "output_file.hpp"

namespace analysis {

std::string format_number(double value) {
    if (std::isnan(value)) return "nan";
    if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
    char text[40];
    const auto end = std::to_chars(text, text + sizeof text, value).ptr;  // shortest text that reads back exactly
    return std::string(text, end);
}

namespace {

// "# columns: t[tau] psi[1] ...": the units, for a reader; tools take the names from the header row.
std::string units_note(const std::vector<Column>& columns) {
    std::string line = "# columns:";
    for (const auto& c : columns) {
        line.append(" ").append(c.name);
        if (!c.unit.empty()) line.append("[").append(c.unit).append("]");
    }
    return line.append("\n");
}

std::string header_row(const std::vector<Column>& columns) {
    std::string line;
    for (std::size_t k = 0; k < columns.size(); ++k) line.append(k ? "\t" : "").append(columns[k].name);
    return line.append("\n");
}

std::string row_text(const Table& table, std::size_t r) {
    std::string line;
    const auto& row = table.rows[r];
    if (!table.row_labels.empty()) line.append(table.row_labels.at(r)).append(row.empty() ? "" : "\t");
    if (!table.row_words.empty())
        for (const std::string& word : table.row_words.at(r)) line.append(word).append("\t");
    for (std::size_t k = 0; k < row.size(); ++k) line.append(k ? "\t" : "").append(format_number(row[k]));
    return line.append("\n");
}

}  // namespace

std::string table_text(const Table& table) {
    std::string text;
    for (const auto& note : table.notes) text.append("# ").append(note).append("\n");
    text += units_note(table.columns);
    text += header_row(table.columns);
    for (std::size_t r = 0; r < table.rows.size(); ++r) text += row_text(table, r);
    return text;
}

void write_table(const std::string& path, const Table& table) { common::write_file_atomically(path, table_text(table)); }

void write_table_folder(const std::string& folder, const std::vector<std::pair<std::string, Table>>& tables) {
    namespace fs = std::filesystem;
    const fs::path partial = common::partial_path(folder);
    std::error_code error;
    try {
        fs::remove_all(partial);
        fs::create_directory(partial);
        for (const auto& [name, table] : tables) write_table((partial / name).string(), table);
        fs::rename(partial, folder);
    } catch (const fs::filesystem_error& e) {
        fs::remove_all(partial, error);
        throw common::WriteFailed(folder + ": " + e.what());
    } catch (const common::WriteFailed&) {
        fs::remove_all(partial, error);
        throw;
    }
}

}  // namespace analysis
