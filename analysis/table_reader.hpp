// Reads a table written by edstat back: the header row of column names, then the rows, each
// checked. A damaged table (a row with too few or too many fields, a field that is not a number
// in a numeric column, no header row, no rows) is refused with InputError naming the file and line.
#pragma once

#include <string>
#include <vector>

namespace analysis {

struct ReadTable {
    std::string path;
    std::vector<std::string> columns;
    std::vector<std::vector<double>> rows;   // text fields (run names) read as NaN
    std::vector<std::vector<bool>> is_text;  // [row][column]: the field is not a number
    std::vector<int> lines;                  // the line number of each row in the file
    // The column's values; throws InputError naming the table and the columns it has when there is
    // no such column, or the line of the first field in it that is not a number.
    std::vector<double> column(const std::string& name) const;
};

ReadTable read_table(const std::string& path);

// Parses a whole field as a number ("nan", "inf", "-inf" included); false when it is not one.
bool parse_number(const std::string& field, double& value);

}  // namespace analysis
