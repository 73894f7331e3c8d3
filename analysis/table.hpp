// Plain-text tables: '#' notes (the command, the inputs, a "# columns:" line with the units), then
// one uncommented header row of column names, then one row per line, tab-separated. Numbers are
// written in their shortest round-trip form (std::to_chars), so identical input gives identical
// bytes and every number reads back exactly; "nan", "inf" and "-inf" stand for themselves.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace analysis {

struct Column {
    std::string name, unit;
};

struct Table {
    std::vector<std::string> notes;  // header lines, without the leading '# '
    std::vector<Column> columns;
    std::vector<std::vector<double>> rows;
    std::vector<std::string> row_labels;  // when set, a first text column (named by columns[0])
    // When set, more text columns after the label, one list per row (named by columns[1] on).
    std::vector<std::vector<std::string>> row_words;
};

std::string format_number(double value);

// The whole table as text, as write_table writes it.
std::string table_text(const Table& table);

// Writes the table to `path` atomically (PATH.partial, fsync, rename), or to standard output when
// `path` is "-". Throws common::WriteFailed, leaving nothing behind. The caller checks the path and
// holds its lock.
void write_table(const std::string& path, const Table& table);

// Writes several tables (file name, table) as one new folder, all or nothing: they are written into
// FOLDER.partial (a stale one, left by a killed writer under the caller's lock, is replaced), which
// is then renamed to `folder`. The caller checks that `folder` does not exist and holds its lock.
// Throws common::WriteFailed, leaving nothing behind.
void write_table_folder(const std::string& folder, const std::vector<std::pair<std::string, Table>>& tables);

}  // namespace analysis
