// MAT v5 recordings with matio (Recorder.h describes the chunked and the final layout).
#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <matio.h>

#include "io/MatStructure.h"
#include "io/RecordFormat.h"
#include "model/JsonFile.h"

namespace ehss::io {

namespace {

struct MatFile {
    mat_t* mat = nullptr;
    ~MatFile() {
        if (mat) Mat_Close(mat);
    }
    int close() {  // Mat_Close's return code (fclose errors included)
        const int rc = mat ? Mat_Close(mat) : 0;
        mat = nullptr;
        return rc;
    }
};

struct MatVar {
    matvar_t* v = nullptr;
    explicit MatVar(matvar_t* p) : v(p) {}
    ~MatVar() {
        if (v) Mat_VarFree(v);
    }
    MatVar(const MatVar&) = delete;
    MatVar& operator=(const MatVar&) = delete;
};

std::string varName(const std::string& signal) {
    std::string n = signal;
    for (char& c : n) {
        if (c == '.') c = '_';
    }
    return n;
}

matvar_t* charVar(const char* name, const std::string& text) {
    size_t dims[2] = {1, text.size()};
    return Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UTF8, 2, dims, const_cast<char*>(text.data()), 0);
}

matvar_t* scalarVar(double v) {
    size_t dims[2] = {1, 1};
    return Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, &v, 0);
}

// matio ignores most short fwrite()s (a full disk: ENOSPC), so every write is verified
// afterwards against the file on disk (ElementWalk); errno is kept for the message.
thread_local int gFirstErrno = 0;  // per writer thread (reset by each verified section)
void noteErrno() {
    if (errno != 0 && gFirstErrno == 0) gFirstErrno = errno;
}

void write(mat_t* mat, matvar_t* var, const std::string& path, const char* what) {
    MatVar owner(var);
    errno = 0;
    const int rc = var ? Mat_VarWrite(mat, var, MAT_COMPRESSION_NONE) : -1;
    noteErrno();
    if (rc != 0) {
        throw std::runtime_error(path + ": matio failed to write '" + std::string(what) + "'" +
                                 (gFirstErrno ? ": " + errnoText(gFirstErrno) : std::string()));
    }
}

// The top-level elements of a MAT v5 file from byte `from` on: each starts with an 8-byte tag
// (uint32 type, uint32 byte count, native byte order as matio writes them). A write cut short
// by a full disk shows as an element that runs past the end of the file, as too few elements,
// or (matio fills in the count from the file position after writing the data, which a failed
// write does not move) as an element smaller than the data it should hold.
struct ElementWalk {
    std::vector<std::uint64_t> bytes;  // each whole element's byte count
    std::uint64_t end = 0;             // where the last whole element ends
    std::uint64_t size = 0;            // the file's size
};

ElementWalk walkElements(const std::string& path, std::uint64_t from) {
    ElementWalk w;
    w.end = from;
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw std::runtime_error(path + ": cannot reopen to verify: " + errnoText(errno));
    struct stat st {};
    if (::fstat(fd, &st) == 0) w.size = static_cast<std::uint64_t>(st.st_size);
    while (w.end + 8 <= w.size) {
        std::uint32_t tag[2];
        if (::pread(fd, tag, sizeof tag, static_cast<off_t>(w.end)) != static_cast<ssize_t>(sizeof tag)) break;
        const std::uint64_t next = w.end + 8 + tag[1];
        if (next > w.size) break;
        w.end = next;
        w.bytes.push_back(tag[1]);
    }
    ::close(fd);
    return w;
}

// Throws unless the elements after `from` are exactly the ones written, each at least as
// large as its data (minBytes), and end at the end of the file; returns that end.
std::uint64_t verifyElements(const std::string& path, std::uint64_t from, const std::vector<std::uint64_t>& minBytes) {
    const ElementWalk w = walkElements(path, from);
    std::size_t whole = 0;
    while (whole < w.bytes.size() && whole < minBytes.size() && w.bytes[whole] >= minBytes[whole]) ++whole;
    if (whole == minBytes.size() && w.bytes.size() == minBytes.size() && w.end == w.size) return w.end;
    const std::string reason = gFirstErrno ? errnoText(gFirstErrno) : "the file on disk is shorter than written";
    throw std::runtime_error(path + ": write failed: " + reason + ": " + std::to_string(whole) + " of " +
                             std::to_string(minBytes.size()) + " variables complete on disk");
}

// Smallest byte count of a whole double matrix element of n values: array flags, dimensions,
// name and data tag take at least 48 bytes besides the data.
std::uint64_t matrixMinBytes(std::size_t n) { return 48 + 8 * static_cast<std::uint64_t>(n); }

// A real double matrix (rows x cols, column-major data) as one MAT v5 miMATRIX element in
// native byte order, as matio writes and reads it: array flags (mxDOUBLE_CLASS), dimensions,
// name (padded to 8 bytes), data. The chunks are written with this instead of Mat_VarWrite:
// matio keeps the name of every variable it writes (a strdup and a pointer in mat_t's
// directory, about 40 bytes) and compares each new name with all of them, so a recording's
// one chunk per 50 ms flush grew the process by about 3 MB and its writes by O(chunks) per
// hour (tests/bench/bench_mat_recording).
// The element's tag, array flags, dimensions, name and data tag: its data (8 rows cols bytes)
// follows. Throws if it does not fit a MAT v5 element.
void appendMatrixHeader(std::vector<unsigned char>& out, const char* name, std::size_t rows, std::size_t cols) {
    constexpr std::uint32_t kMiInt8 = 1, kMiInt32 = 5, kMiUint32 = 6, kMiDouble = 9, kMiMatrix = 14;
    constexpr std::uint32_t kDoubleClass = 6;
    const std::size_t nameLen = std::strlen(name);
    const std::size_t namePadded = (nameLen + 7) / 8 * 8;
    const std::uint64_t dataBytes = 8 * static_cast<std::uint64_t>(rows) * cols;
    const std::uint64_t body = 16 + 16 + 8 + namePadded + 8 + dataBytes;
    if (body > UINT32_MAX || rows > INT32_MAX || cols > INT32_MAX) {
        throw std::runtime_error(std::string("'") + name + "': " + std::to_string(rows) + " x " +
                                 std::to_string(cols) + " values do not fit one MAT v5 element (4 GiB)");
    }
    const auto u32 = [&out](std::uint32_t v) {
        const auto* b = reinterpret_cast<const unsigned char*>(&v);
        out.insert(out.end(), b, b + 4);
    };
    u32(kMiMatrix), u32(static_cast<std::uint32_t>(body));
    u32(kMiUint32), u32(8), u32(kDoubleClass), u32(0);
    u32(kMiInt32), u32(8), u32(static_cast<std::uint32_t>(rows)), u32(static_cast<std::uint32_t>(cols));
    u32(kMiInt8), u32(static_cast<std::uint32_t>(nameLen));
    out.insert(out.end(), name, name + nameLen);
    out.insert(out.end(), namePadded - nameLen, 0);
    u32(kMiDouble), u32(static_cast<std::uint32_t>(dataBytes));
}

void appendMatrixElement(std::vector<unsigned char>& out, const char* name, const double* data, std::size_t rows,
                         std::size_t cols) {
    out.reserve(out.size() + 64 + std::strlen(name) + 8 * rows * cols);
    appendMatrixHeader(out, name, rows, cols);
    const auto* d = reinterpret_cast<const unsigned char*>(data);
    out.insert(out.end(), d, d + 8 * rows * cols);
}

// write(2) all of it or throw naming the file, the variable and errno (first one kept).
void writeAll(int fd, const unsigned char* p, std::size_t n, const std::string& path, const char* what) {
    while (n > 0) {
        const ssize_t w = ::write(fd, p, n);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) {
            const int err = w < 0 ? errno : ENOSPC;
            if (gFirstErrno == 0) gFirstErrno = err;
            throw std::runtime_error(path + ": cannot write '" + what + "': " + errnoText(err));
        }
        p += w;
        n -= static_cast<std::size_t>(w);
    }
}

// The chunks this writer appended from byte `from` to `end` (appendMatrixElement's layout):
// where each one's column-major data starts, and its rows.
struct ChunkPlace {
    std::uint64_t data;
    std::uint64_t rows;
};
std::vector<ChunkPlace> chunkPlaces(const std::string& path, std::uint64_t from, std::uint64_t end, std::size_t cols) {
    std::vector<ChunkPlace> out;
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw std::runtime_error(path + ": cannot reopen for consolidation: " + errnoText(errno));
    std::uint64_t at = from;
    while (at < end) {
        // tag [0, 1], array flags [2, 5], dimensions [6, 9] (rows, cols at 8, 9), name tag [10, 11]
        std::uint32_t h[12];
        if (::pread(fd, h, sizeof h, static_cast<off_t>(at)) != static_cast<ssize_t>(sizeof h) || h[0] != 14 ||
            h[9] != static_cast<std::uint32_t>(cols) || h[8] == 0) {
            ::close(fd);
            throw std::runtime_error(path + ": chunk at byte " + std::to_string(at) + " is not a " +
                                     std::to_string(cols) + "-column double matrix");
        }
        const std::uint64_t namePadded = (std::uint64_t{h[11]} + 7) / 8 * 8;
        out.push_back({at + 56 + namePadded, h[8]});
        at += 8 + std::uint64_t{h[1]};
    }
    ::close(fd);
    return out;
}

// The header variables' smallest byte counts: their text, and one double per parameter.
std::vector<std::uint64_t> headerMinBytes(const nlohmann::json& header, const std::vector<std::string>& columns) {
    std::uint64_t names = 0;
    for (const auto& c : columns) names += c.size() + 1;
    return {header.dump().size(), names - 1, 8 * static_cast<std::uint64_t>(header.at("parameters").size())};
}

constexpr std::uint64_t kMatHeaderBytes = 128;

// params.<group>.<name> from the flat {"group.name": value} object.
matvar_t* paramsStruct(const nlohmann::json& params) {
    std::map<std::string, std::vector<std::pair<std::string, double>>> groups;
    for (auto it = params.begin(); it != params.end(); ++it) {
        const auto dot = it.key().find('.');
        groups[it.key().substr(0, dot)].emplace_back(it.key().substr(dot + 1), it.value().get<double>());
    }
    std::vector<const char*> gnames;
    for (const auto& [g, _] : groups) gnames.push_back(g.c_str());
    gnames.push_back(nullptr);
    size_t dims[2] = {1, 1};
    matvar_t* top = Mat_VarCreateStruct2("params", 2, dims, gnames.data());
    for (const auto& [g, entries] : groups) {
        std::vector<const char*> names;
        for (const auto& e : entries) names.push_back(e.first.c_str());
        names.push_back(nullptr);
        matvar_t* sub = Mat_VarCreateStruct2(nullptr, 2, dims, names.data());
        for (const auto& e : entries) Mat_VarSetStructFieldByName(sub, e.first.c_str(), 0, scalarVar(e.second));
        Mat_VarSetStructFieldByName(top, g.c_str(), 0, sub);
    }
    return top;
}

// Characters a char variable of a recording may hold (header_json and signal_names take a few kB).
constexpr std::size_t kMaxCharVariable = std::size_t{16} << 20;

// A real char variable's text; empty if it is missing or of another kind. Its size is checked
// from the variable's info before matio reads (and allocates) its data: a few kB of compressed
// file can declare gigabytes (found by fuzz_recording_mat: out of memory).
std::string readChar(mat_t* mat, const char* name, const std::string& path) {
    {
        MatVar info(Mat_VarReadInfo(mat, name));
        if (!info.v || info.v->class_type != MAT_C_CHAR || info.v->rank != 2) return {};
        const std::size_t rows = info.v->dims[0], cols = info.v->dims[1];
        if (rows != 0 && cols > kMaxCharVariable / rows) {
            throw std::invalid_argument(path + ": '" + name + "' declares " + std::to_string(rows) + " x " +
                                        std::to_string(cols) + " characters; at most " +
                                        std::to_string(kMaxCharVariable) + " are allowed");
        }
    }
    MatVar v(Mat_VarRead(mat, name));
    if (!v.v || v.v->class_type != MAT_C_CHAR || v.v->isComplex || !v.v->data) return {};
    if (v.v->data_size != 1 && v.v->data_size != 2) return {};
    // The characters the dimensions declare (checked above), never more than the data holds.
    const std::size_t n = std::min(v.v->nbytes / static_cast<std::size_t>(v.v->data_size),
                                   v.v->rank == 2 ? v.v->dims[0] * v.v->dims[1] : std::size_t{0});
    std::string s;
    if (v.v->data_size == 1) {
        s.assign(static_cast<const char*>(v.v->data), n);
    } else {
        const auto* d = static_cast<const std::uint16_t*>(v.v->data);
        for (std::size_t i = 0; i < n; ++i) s.push_back(static_cast<char>(d[i]));
    }
    return s;
}

// A recording's numbers are real double matrices whose element count matio's int-indexed
// reads can address; anything else (complex, single, integer, sparse, cell) is refused
// rather than read as wrong values.
void checkRealDouble(const matvar_t* v, const std::string& path, const std::string& what) {
    const std::string name = "'" + clipForMessage(what) + "'";
    if (v->class_type != MAT_C_DOUBLE) throw std::invalid_argument(path + ": " + name + " is not a double matrix");
    if (v->isComplex) throw std::invalid_argument(path + ": " + name + " is complex (a recording holds real values)");
    if (v->rank != 2) throw std::invalid_argument(path + ": " + name + " is not two-dimensional");
    if (v->dims[0] != 0 && v->dims[1] > static_cast<std::size_t>(INT_MAX) / v->dims[0]) {
        throw std::invalid_argument(path + ": " + name + " is too large");
    }
}

std::vector<std::unique_ptr<MatVar>> chunkInfos(mat_t* mat) {
    std::vector<std::unique_ptr<MatVar>> out;
    Mat_Rewind(mat);
    while (matvar_t* info = Mat_VarReadNextInfo(mat)) {
        auto owner = std::make_unique<MatVar>(info);
        if (info->name && std::strncmp(info->name, "chunk_", 6) == 0) out.push_back(std::move(owner));
    }
    return out;
}

void writeHeaderVars(mat_t* mat, const std::string& path, const nlohmann::json& header,
                     const std::vector<std::string>& columns) {
    std::string names;
    for (std::size_t i = 0; i < columns.size(); ++i) names += (i ? "," : "") + columns[i];
    write(mat, charVar("header_json", header.dump()), path, "header_json");
    write(mat, charVar("signal_names", names), path, "signal_names");
    write(mat, paramsStruct(header.at("parameters")), path, "params");
}

class MatFormat final : public RecordFormat {
public:
    MatFormat(const std::string& path, const nlohmann::json& header, const std::vector<std::string>& columns)
        : path_(path), header_(header), columns_(columns) {
        gFirstErrno = 0;
        file_.mat = Mat_CreateVer(path.c_str(), "ehss-lab recording (MAT v5, chunked while running)", MAT_FT_MAT5);
        if (!file_.mat) {
            throw std::invalid_argument("--record '" + path + "': cannot create MAT file: " + errnoText(errno));
        }
        try {
            writeHeaderVars(file_.mat, path_, header_, columns_);
            pending_ = headerMinBytes(header_, columns_);
            errno = 0;
            const int rc = file_.close();
            noteErrno();
            if (rc != 0) throw std::runtime_error(path_ + ": close failed: " + errnoText(gFirstErrno ? gFirstErrno : EIO));
            verified_ = verifyElements(path_, verified_, pending_);
            headerEnd_ = verified_;
            pending_.clear();
            // The chunks go straight to the file (appendMatrixElement), one write(2) each.
            fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
            if (fd_ < 0) throw std::runtime_error(path_ + ": cannot reopen to append: " + errnoText(errno));
        } catch (const std::runtime_error& e) {
            throw std::invalid_argument("--record '" + path + "': cannot write the file: " + e.what());
        }
    }

    ~MatFormat() override { closeFd(); }

    void writeRows(const double* v, std::size_t rows, std::size_t cols) override {
        if (failed_) throw std::runtime_error(path_ + ": writing after a failed write");
        // Column-major rows x cols matrix.
        colMajor_.resize(rows * cols);
        for (std::size_t r = 0; r < rows; ++r) {
            for (std::size_t c = 0; c < cols; ++c) colMajor_[c * rows + r] = v[r * cols + c];
        }
        char name[32];
        std::snprintf(name, sizeof name, "chunk_%06zu", ++chunks_);
        pending_.push_back(matrixMinBytes(rows * cols));
        try {
            element_.clear();
            appendMatrixElement(element_, name, colMajor_.data(), rows, cols);
            writeAll(fd_, element_.data(), element_.size(), path_, name);
        } catch (const std::runtime_error&) {
            restoreLastFlush();
            throw;
        }
    }

    // The chunks are written unbuffered (write(2), every short write reported); still verify
    // that every variable written since the last flush is whole on disk. On a failure the file
    // is cut back to the last verified flush, so it stays a valid chunked recording.
    void flush() override {
        if (failed_) throw std::runtime_error(path_ + ": writing after a failed write");
        try {
            verified_ = verifyElements(path_, verified_, pending_);
            pending_.clear();
            gFirstErrno = 0;
        } catch (const std::runtime_error&) {
            restoreLastFlush();
            throw;
        }
    }

    // One column variable per signal, assembled chunk by chunk (one column in memory at a
    // time), into FILE.tmp; renamed over FILE only once the temp file is verified whole and
    // synced. On any failure the temp file is removed and the chunked FILE kept.
    void finish() override {
        flush();
        if (!closeFd()) throw std::runtime_error(path_ + ": close failed: " + errnoText(gFirstErrno));
        const std::string tmp = path_ + ".tmp";
        try {
            consolidate(tmp);
        } catch (const std::runtime_error& e) {
            std::remove(tmp.c_str());
            throw std::runtime_error(std::string(e.what()) + "; the chunked recording " + path_ +
                                     " is kept (replay reads it)");
        }
        std::error_code ec;
        std::filesystem::rename(tmp, path_, ec);
        if (ec) {
            std::remove(tmp.c_str());
            throw std::runtime_error(path_ + ": cannot replace with the consolidated file: " + ec.message() +
                                     "; the chunked recording is kept");
        }
    }

private:
    // After a failed write: no more writes, and the file cut back to the last verified flush
    // (closed first, so matio's buffer cannot land behind the cut).
    void restoreLastFlush() {
        failed_ = true;
        closeFd();
        if (verified_ > kMatHeaderBytes) static_cast<void>(::truncate(path_.c_str(), static_cast<off_t>(verified_)));
    }

    // false (errno noted) if close(2) reports an error.
    bool closeFd() {
        if (fd_ < 0) return true;
        const int rc = ::close(fd_);
        fd_ = -1;
        if (rc != 0) {
            if (gFirstErrno == 0) gFirstErrno = errno ? errno : EIO;
            return false;
        }
        return true;
    }

    // Streams each column from the chunks into its variable (a MiB at a time: an 8-hour
    // recording's column is 230 MB), the header variables written by matio first.
    void consolidate(const std::string& tmp) {
        gFirstErrno = 0;
        const auto chunks = chunkPlaces(path_, headerEnd_, verified_, columns_.size());
        std::uint64_t total = 0;
        for (const ChunkPlace& c : chunks) total += c.rows;
        {
            MatFile out;
            out.mat = Mat_CreateVer(tmp.c_str(), "ehss-lab recording (MAT v5)", MAT_FT_MAT5);
            if (!out.mat) throw std::runtime_error(tmp + ": cannot create: " + errnoText(errno));
            writeHeaderVars(out.mat, tmp, header_, columns_);
            errno = 0;
            const int rc = out.close();
            noteErrno();
            if (rc != 0) throw std::runtime_error(tmp + ": close failed: " + errnoText(gFirstErrno ? gFirstErrno : EIO));
        }
        std::vector<std::uint64_t> minBytes = headerMinBytes(header_, columns_);
        const int in = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
        const int out = ::open(tmp.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
        const auto closeBoth = [&] {
            const bool inOk = in < 0 || ::close(in) == 0;
            const bool outOk = out < 0 || ::close(out) == 0;
            const bool ok = inOk && outOk;
            if (!ok && gFirstErrno == 0) gFirstErrno = errno ? errno : EIO;
            return ok;
        };
        try {
            if (in < 0 || out < 0) throw std::runtime_error((in < 0 ? path_ : tmp) + ": cannot open: " + errnoText(errno));
            std::vector<unsigned char> buf;
            constexpr std::size_t kBuffer = 1 << 20;
            for (std::size_t c = 0; c < columns_.size(); ++c) {
                const std::string n = varName(columns_[c]);
                buf.clear();
                appendMatrixHeader(buf, n.c_str(), total, 1);
                minBytes.push_back(matrixMinBytes(total));
                for (const ChunkPlace& ch : chunks) {
                    // Column c of a column-major rows x cols chunk: bytes [8 c rows, 8 (c+1) rows).
                    const std::size_t bytes = 8 * ch.rows;
                    const std::size_t at = buf.size();
                    buf.resize(at + bytes);
                    if (::pread(in, buf.data() + at, bytes, static_cast<off_t>(ch.data + 8 * c * ch.rows)) !=
                        static_cast<ssize_t>(bytes)) {
                        throw std::runtime_error(path_ + ": cannot read back the chunk at byte " + std::to_string(ch.data));
                    }
                    if (buf.size() >= kBuffer) {
                        writeAll(out, buf.data(), buf.size(), tmp, n.c_str());
                        buf.clear();
                    }
                }
                writeAll(out, buf.data(), buf.size(), tmp, n.c_str());
            }
        } catch (const std::runtime_error&) {
            closeBoth();
            throw;
        }
        if (!closeBoth()) throw std::runtime_error(tmp + ": close failed: " + errnoText(gFirstErrno));
        verifyElements(tmp, kMatHeaderBytes, minBytes);
        const int fd = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd < 0 || ::fsync(fd) != 0) {
            const int err = errno;
            if (fd >= 0) ::close(fd);
            throw std::runtime_error(tmp + ": fsync failed: " + errnoText(err));
        }
        ::close(fd);
    }

    std::string path_;
    nlohmann::json header_;
    std::vector<std::string> columns_;
    MatFile file_;  // the header only: closed once it is written
    int fd_ = -1;   // the chunked file, appended to
    std::vector<double> colMajor_;
    std::vector<unsigned char> element_;  // one chunk's element, reused
    std::size_t chunks_ = 0;
    std::vector<std::uint64_t> pending_;      // smallest sizes of the variables written since the last verified flush
    std::uint64_t verified_ = kMatHeaderBytes;  // the file is whole up to here
    std::uint64_t headerEnd_ = kMatHeaderBytes;  // where the chunks begin
    bool failed_ = false;
};

}  // namespace

std::unique_ptr<RecordFormat> makeMatFormat(const std::string& path, const nlohmann::json& header,
                                            const std::vector<std::string>& columns) {
    return std::make_unique<MatFormat>(path, header, columns);
}

void readMatRecording(const std::string& path, bool& complete, const HeaderCallback& onHeader,
                      const RowCallback& onRow) {
    checkMatStructure(path);  // before matio trusts any size the file declares
    MatFile f;
    f.mat = Mat_Open(path.c_str(), MAT_ACC_RDONLY);
    if (!f.mat) throw std::invalid_argument(path + ": not a readable MAT file");
    const std::string headerText = readChar(f.mat, "header_json", path);
    if (headerText.empty()) {
        throw std::invalid_argument(path + ": no valid 'header_json' variable (not an ehss-lab recording)");
    }
    const nlohmann::json header = model::parseJsonText(headerText, path + ": header_json");
    std::vector<std::string> columns;
    {
        const std::string names = readChar(f.mat, "signal_names", path);
        if (names.empty()) throw std::invalid_argument(path + ": no 'signal_names' variable");
        std::size_t s = 0;
        for (;;) {
            const auto p = names.find(',', s);
            columns.push_back(names.substr(s, p == std::string::npos ? std::string::npos : p - s));
            if (p == std::string::npos) break;
            s = p + 1;
        }
    }
    onHeader(header, columns);
    const std::size_t cols = columns.size();
    std::vector<double> row(cols);
    // Chunked (a run that did not close): rows chunk by chunk.
    complete = true;
    const auto chunks = chunkInfos(f.mat);
    const bool chunked = !chunks.empty();
    for (const auto& owner : chunks) {
        matvar_t* info = owner->v;
        checkRealDouble(info, path, info->name);
        if (info->dims[1] != cols) {
            throw std::invalid_argument(path + ": '" + clipForMessage(info->name) + "' has " +
                                        std::to_string(info->dims[1]) + " columns, the header " +
                                        std::to_string(cols));
        }
        const std::size_t rows = info->dims[0];
        std::vector<double> data(rows * cols);
        int start[2] = {0, 0}, stride[2] = {1, 1};
        int edge[2] = {static_cast<int>(rows), static_cast<int>(cols)};
        if (Mat_VarReadData(f.mat, info, data.data(), start, stride, edge) != 0) {
            throw std::invalid_argument(path + ": cannot read '" + clipForMessage(info->name) + "'");
        }
        for (std::size_t r = 0; r < rows; ++r) {
            for (std::size_t c = 0; c < cols; ++c) row[c] = data[c * rows + r];
            onRow(columns, row.data());
        }
    }
    if (chunked) {
        complete = false;
        return;
    }
    // Final: one column per signal, read in blocks of rows.
    std::vector<std::unique_ptr<MatVar>> owners;
    std::size_t rows = 0;
    {
        // Neither chunks nor signals yet: a run that has only written its header.
        MatVar first(Mat_VarReadInfo(f.mat, varName(columns[0]).c_str()));
        if (!first.v) {
            complete = false;
            return;
        }
    }
    for (std::size_t c = 0; c < cols; ++c) {
        owners.push_back(std::make_unique<MatVar>(Mat_VarReadInfo(f.mat, varName(columns[c]).c_str())));
        const matvar_t* v = owners.back()->v;
        const std::string name = "signal '" + clipForMessage(columns[c]) + "'";
        if (!v) throw std::invalid_argument(path + ": " + name + " is missing");
        checkRealDouble(v, path, varName(columns[c]));
        if (v->dims[1] != 1) throw std::invalid_argument(path + ": " + name + " is not a column vector");
        const std::size_t n = v->dims[0];
        if (c == 0) rows = n;
        else if (n != rows) throw std::invalid_argument(path + ": " + name + " has a different length");
    }
    constexpr std::size_t kBlock = 4096;
    std::vector<double> block(kBlock * cols);
    for (std::size_t r0 = 0; r0 < rows; r0 += kBlock) {
        const std::size_t n = std::min(kBlock, rows - r0);
        for (std::size_t c = 0; c < cols; ++c) {
            if (Mat_VarReadDataLinear(f.mat, owners[c]->v, &block[c * kBlock], static_cast<int>(r0), 1,
                                      static_cast<int>(n)) != 0) {
                throw std::invalid_argument(path + ": cannot read signal '" + clipForMessage(columns[c]) + "'");
            }
        }
        for (std::size_t r = 0; r < n; ++r) {
            for (std::size_t c = 0; c < cols; ++c) row[c] = block[c * kBlock + r];
            onRow(columns, row.data());
        }
    }
}

}  // namespace ehss::io
