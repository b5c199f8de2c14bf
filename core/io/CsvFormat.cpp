// CSV recordings: '#'-prefixed JSON header block, a row of names, one row per tick.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include <sys/stat.h>
#include <unistd.h>

#include "io/RecordFormat.h"
#include "model/JsonFile.h"
#include "model/Number.h"

namespace ehss::io {

namespace {

// After the last row, finish() writes the trailer "# end: N rows", so a reader can tell a
// complete recording from one cut short by a crash or a full disk.
class CsvFormat final : public RecordFormat {
public:
    CsvFormat(const std::string& path, const nlohmann::json& header, const std::vector<std::string>& columns)
        : path_(path) {
        f_ = std::fopen(path.c_str(), "w");
        if (!f_) {
            throw std::invalid_argument("--record '" + path + "': cannot create file: " + errnoText(errno));
        }
        try {
            std::istringstream lines(header.dump(1));
            std::string line;
            while (std::getline(lines, line)) put("# " + line + "\n");
            std::string names;
            for (std::size_t i = 0; i < columns.size(); ++i) names += (i ? "," : "") + columns[i];
            put(names + "\n");
            flush();
        } catch (const std::runtime_error& e) {
            throw std::invalid_argument("--record '" + path + "': cannot write the file: " + e.what());
        }
    }
    ~CsvFormat() override {
        if (f_) std::fclose(f_);
    }

    void writeRows(const double* v, std::size_t rows, std::size_t cols) override {
        char buf[32];
        for (std::size_t r = 0; r < rows; ++r) {
            for (std::size_t c = 0; c < cols; ++c) {
                const int n = std::snprintf(buf, sizeof buf, c ? ",%.9g" : "%.9g", v[r * cols + c]);
                put(buf, static_cast<std::size_t>(n));
            }
            put("\n", 1);
            rowEnds_.push_back(written_);
        }
        rows_ += rows;
    }
    void flush() override {
        errno = 0;
        if (!f_ || std::fflush(f_) != 0) fail("flush failed");
        flushed_ = written_;
        rowEnds_.clear();
    }
    void finish() override {
        put("# end: " + std::to_string(rows_) + " rows\n");
        flush();
        errno = 0;
        const int rc = std::fclose(f_);
        f_ = nullptr;
        if (rc != 0) fail("close failed");
    }

private:
    void put(const char* p, std::size_t n) {
        errno = 0;
        if (!f_ || std::fwrite(p, 1, n, f_) != n) fail("write failed");
        written_ += n;
    }
    void put(const std::string& s) { put(s.data(), s.size()); }
    // The first failed write ends the file: closed (what stdio still buffers may land), then cut
    // back to the end of the last whole row on disk, so the file holds the header and whole rows
    // only (a write cut short by a full disk or a file size limit leaves no partial row behind,
    // and no row that reached the disk is lost). A failure before the header was flushed leaves
    // the file as it is (the constructor refuses it).
    [[noreturn]] void fail(const char* what) {
        const int err = errno ? errno : EIO;
        if (f_) {
            std::fclose(f_);
            f_ = nullptr;
            struct stat st {};
            if (flushed_ > 0 && ::stat(path_.c_str(), &st) == 0) {
                const auto size = static_cast<std::size_t>(st.st_size);
                std::size_t cut = flushed_;
                for (const std::size_t end : rowEnds_) {
                    if (end <= size) cut = end;
                }
                if (cut < size) static_cast<void>(::truncate(path_.c_str(), static_cast<off_t>(cut)));
            }
        }
        throw std::runtime_error(path_ + ": " + what + ": " + errnoText(err));
    }

    std::string path_;
    std::FILE* f_ = nullptr;
    std::size_t rows_ = 0;
    std::size_t written_ = 0;  // bytes handed to stdio without error
    std::size_t flushed_ = 0;  // bytes on disk at the last successful flush
    std::vector<std::size_t> rowEnds_;  // where each row written since then ends
};

}  // namespace

std::unique_ptr<RecordFormat> makeCsvFormat(const std::string& path, const nlohmann::json& header,
                                            const std::vector<std::string>& columns) {
    return std::make_unique<CsvFormat>(path, header, columns);
}

namespace {

// A line of at most kMaxLine bytes ('\n' removed); false at the end of the file. A file without
// line breaks (/dev/zero, a binary file) is refused at the cap instead of read into one string.
constexpr std::size_t kMaxLine = std::size_t{16} << 20;
bool boundedLine(std::istream& in, std::string& line, const std::string& path) {
    line.clear();
    std::streambuf* sb = in.rdbuf();
    for (;;) {
        const int ch = sb->sbumpc();
        if (ch == std::char_traits<char>::eof()) {
            in.setstate(line.empty() ? std::ios::eofbit | std::ios::failbit : std::ios::eofbit);
            return !line.empty();
        }
        if (ch == '\n') return true;
        line.push_back(static_cast<char>(ch));
        if (line.size() > kMaxLine) {
            throw std::invalid_argument(path + ": a line longer than " + std::to_string(kMaxLine >> 20) +
                                        " MB (not a CSV recording)");
        }
    }
}

}  // namespace

void readCsvRecording(const std::string& path, bool& complete, const HeaderCallback& onHeader,
                      const RowCallback& onRow) {
    std::ifstream in(path);
    if (!in) throw std::invalid_argument(path + ": cannot open recording");
    std::string line, headerText;
    while (boundedLine(in, line, path) && line.rfind("#", 0) == 0) {
        headerText += line.substr(line.size() > 1 ? 2 : 1) + "\n";
        if (headerText.size() > kMaxLine) {
            throw std::invalid_argument(path + ": a header block longer than " + std::to_string(kMaxLine >> 20) + " MB");
        }
    }
    // The model's JSON boundary: nesting depth and numbers checked, the position named, no raw
    // library message (lines count from the file's first, columns from after "# ").
    const nlohmann::json header = model::parseJsonText(headerText, path + ": JSON header block");
    std::vector<std::string> columns;
    {
        std::stringstream ss(line);
        std::string c;
        while (std::getline(ss, c, ',')) columns.push_back(c);
    }
    if (columns.empty()) throw std::invalid_argument(path + ": no column names after the header");
    onHeader(header, columns);
    std::vector<double> row(columns.size());
    std::size_t lineNo = 0, rows = 0;
    complete = false;
    while (boundedLine(in, line, path)) {
        ++lineNo;
        if (line.empty()) continue;
        if (complete) throw std::invalid_argument(path + ": data after the '# end' trailer (line " + std::to_string(lineNo) + ")");
        if (line.rfind("#", 0) == 0) {  // the trailer "# end: N rows" written by finish()
            unsigned long long n = 0;
            char tail = 0;
            if (std::sscanf(line.c_str(), "# end: %llu rows%c", &n, &tail) != 1) {
                throw std::invalid_argument(path + ": data row " + std::to_string(lineNo) + " is malformed");
            }
            if (n != rows) {
                throw std::invalid_argument(path + ": the trailer says " + std::to_string(n) + " rows, the file holds " +
                                            std::to_string(rows));
            }
            complete = true;
            continue;
        }
        const char* p = line.c_str();
        std::size_t c = 0;
        bool ok = true;
        for (; c < row.size(); ++c) {
            const char* end = std::strchr(p, ',');
            if (!end) end = p + std::strlen(p);
            if (model::toNumber(std::string_view(p, static_cast<std::size_t>(end - p)), row[c],
                                model::NonFinite::Accept) != model::NumberStatus::Ok) {
                ok = false;
                break;
            }
            p = end;
            if (c + 1 < row.size()) {
                if (*p != ',') {
                    ok = false;
                    break;
                }
                ++p;
            }
        }
        // A last line cut off by a crash or a full disk is ignored (the file then has no
        // trailer: complete = false); a bad line elsewhere is an error.
        if (!ok || *p != '\0') {
            if (in.peek() == EOF) break;
            throw std::invalid_argument(path + ": data row " + std::to_string(lineNo) + " is malformed");
        }
        ++rows;
        onRow(columns, row.data());
    }
}

}  // namespace ehss::io
