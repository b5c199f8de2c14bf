#pragma once
// File formats behind the Recorder (writer thread only) and the replay reader.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ehss::io {

class RecordFormat {
public:
    virtual ~RecordFormat() = default;
    // rows x cols values, row-major.
    virtual void writeRows(const double* values, std::size_t rows, std::size_t cols) = 0;
    virtual void flush() = 0;   // everything written so far is on disk and the file is valid
    virtual void finish() = 0;  // final form; throws std::runtime_error on I/O errors
};

// Both throw std::invalid_argument if the file cannot be created.
std::unique_ptr<RecordFormat> makeCsvFormat(const std::string& path, const nlohmann::json& header,
                                            const std::vector<std::string>& columns);
std::unique_ptr<RecordFormat> makeMatFormat(const std::string& path, const nlohmann::json& header,
                                            const std::vector<std::string>& columns);

using RowCallback = std::function<void(const std::vector<std::string>& columns, const double* row)>;
// Called with the header JSON and the column names before any row: it validates them (throws
// std::invalid_argument), so a row is only ever handed out with the columns the header promises.
using HeaderCallback = std::function<void(const nlohmann::json& header, const std::vector<std::string>& columns)>;
// complete = false for a CSV without its "# end: N rows" trailer or a chunked MAT file (a run
// that did not finish: crash, full disk). Throw std::invalid_argument naming the file.
void readCsvRecording(const std::string& path, bool& complete, const HeaderCallback& onHeader,
                      const RowCallback& onRow);
void readMatRecording(const std::string& path, bool& complete, const HeaderCallback& onHeader,
                      const RowCallback& onRow);

// errno in words and by number, as a failed write reports it: "No space left on device (errno 28)".
std::string errnoText(int err);

// text, or its first max characters and "..." (file contents quoted in error messages).
std::string clipForMessage(const std::string& text, std::size_t max = 80);

}  // namespace ehss::io
