#include "io/MatStructure.h"

#include <zlib.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

namespace ehss::io {
namespace {

// MAT v5 data types and array classes (MathWorks, "MAT-File Format", R2023a, tables 1-2 and 1-3).
enum : std::uint32_t {
    miINT8 = 1, miUINT8, miINT16, miUINT16, miINT32, miUINT32, miSINGLE, miDOUBLE = 9,
    miINT64 = 12, miUINT64, miMATRIX, miCOMPRESSED, miUTF8, miUTF16, miUTF32
};
enum : std::uint32_t { mxCELL = 1, mxSTRUCT, mxOBJECT, mxCHAR, mxSPARSE, mxDOUBLE, mxUINT64 = 15 };

std::uint64_t typeBytes(std::uint32_t t) {
    switch (t) {
        case miINT8: case miUINT8: case miUTF8: return 1;
        case miINT16: case miUINT16: case miUTF16: return 2;
        case miINT32: case miUINT32: case miSINGLE: case miUTF32: return 4;
        case miDOUBLE: case miINT64: case miUINT64: return 8;
        default: return 0;
    }
}

// Header elements have fixed caps, so that even the element cut off at the end of a file
// (a recording whose run was killed mid-write) cannot make matio allocate much.
constexpr std::uint64_t kMaxRank = 64;
constexpr std::uint64_t kMaxNameBytes = 4096;
constexpr int kMaxDepth = 32;
// Bytes of a variable kept for the check: a numeric array's header is in its first few hundred
// bytes (its data only has to fit the element); a cell, struct or object is checked whole.
constexpr std::size_t kPrefix = 64 << 10;
constexpr std::size_t kMaxContainer = std::size_t{64} << 20;

struct Tag {
    std::uint32_t type = 0;
    std::uint64_t size = 0;  // bytes of data
    std::uint64_t data = 0;  // offset of the data in the buffer
    std::uint64_t next = 0;  // offset of the next element (8-byte aligned)
};

class Checker {
public:
    Checker(std::string path, bool swap) : path_(std::move(path)), swap_(swap) {}

    [[noreturn]] void fail(std::uint64_t at, const std::string& why) const {
        throw std::invalid_argument(path_ + ": byte " + std::to_string(at) + ": " + why +
                                    " (not a MAT file this program can read safely)");
    }

    std::uint32_t u32(const unsigned char* p) const {
        std::uint32_t v;
        std::memcpy(&v, p, 4);
        return swap_ ? __builtin_bswap32(v) : v;
    }

    // The variable whose element holds `n` bytes (its tag excluded) at file offset `base`, of
    // which the first `have` are in `b` (fewer when the file ends inside it or only a prefix was
    // kept). A sub-element that runs past `have` but fits `n` ends the check: what is missing
    // is either data that matio reads into memory this program sized, or the cut-off tail that
    // matio stops at.
    void matrix(const unsigned char* b, std::uint64_t n, std::uint64_t have, std::uint64_t base, int depth) const {
        if (n == 0) return;  // an empty element (an unset struct field or cell)
        if (depth > kMaxDepth) fail(base, "variables nested more than " + std::to_string(kMaxDepth) + " levels deep");
        Tag t;
        if (!tag(b, n, have, 0, base, t, "array flags")) return;
        if (t.type != miUINT32 || t.size != 8) fail(base, "array flags are not two uint32");
        if (t.data + 8 > have) return;
        const std::uint32_t flags = u32(b + t.data);
        const std::uint32_t nzmax = u32(b + t.data + 4);
        const std::uint32_t cls = flags & 0xff;
        const bool complex = (flags & 0x800) != 0;
        if (!tag(b, n, have, t.next, base, t, "dimensions")) return;
        if (t.type != miINT32 || t.size % 4 != 0 || t.size < 8 || t.size > 4 * kMaxRank) {
            fail(base + t.data, "dimensions element of " + std::to_string(t.size) + " bytes (type " +
                                    std::to_string(t.type) + "); 2 to " + std::to_string(kMaxRank) +
                                    " int32 dimensions are allowed");
        }
        if (t.data + t.size > have) return;
        std::uint64_t elements = 1;
        for (std::uint64_t i = 0; i < t.size / 4; ++i) {
            const auto d = static_cast<std::int32_t>(u32(b + t.data + 4 * i));
            if (d < 0) fail(base + t.data + 4 * i, "dimension " + std::to_string(d) + " is negative");
            elements = d == 0 ? 0 : (elements > (std::uint64_t{1} << 62) / static_cast<std::uint64_t>(d))
                                        ? (std::uint64_t{1} << 62)
                                        : elements * static_cast<std::uint64_t>(d);
        }
        if (!tag(b, n, have, t.next, base, t, "array name")) return;
        if ((t.type != miINT8 && t.size != 0) || t.size > kMaxNameBytes) {
            fail(base + t.data, "array name of " + std::to_string(t.size) + " bytes (type " + std::to_string(t.type) +
                                    "); at most " + std::to_string(kMaxNameBytes) + " int8 are allowed");
        }
        std::uint64_t pos = t.next;
        // Each element of a cell or field of a struct is a matrix with its own 8-byte tag: a
        // count the bytes cannot hold is refused before matio allocates a pointer for each.
        auto members = [&](std::uint64_t count, const char* what) {
            const std::uint64_t room = (std::min(n, have) - std::min(pos, std::min(n, have))) / 8;
            if (count > room) {
                fail(base + pos, std::string(what) + " declares " + std::to_string(count) + " members; its " +
                                     std::to_string(std::min(n, have) - std::min(pos, std::min(n, have))) +
                                     " bytes hold at most " + std::to_string(room));
            }
            for (std::uint64_t i = 0; i < count; ++i) {
                Tag m;
                if (!tag(b, n, have, pos, base, m, "member")) return;
                if (m.type != miMATRIX) fail(base + pos, "a member of type " + std::to_string(m.type) + " (not a matrix)");
                if (m.data + m.size > have) fail(base + pos, "a member cut off");
                matrix(b + m.data, m.size, m.size, base + m.data, depth + 1);
                pos = m.next;
            }
        };
        switch (cls) {
            case mxCELL: members(elements, "a cell"); return;
            case mxOBJECT:
                if (!tag(b, n, have, pos, base, t, "class name")) return;
                if (t.type != miINT8 || t.size > kMaxNameBytes) fail(base + t.data, "class name is not short int8 text");
                pos = t.next;
                [[fallthrough]];
            case mxSTRUCT: {
                if (!tag(b, n, have, pos, base, t, "field name length")) return;
                if (t.type != miINT32 || t.size != 4 || t.data + 4 > have) fail(base + pos, "field name length is not one int32");
                const std::uint32_t len = u32(b + t.data);
                if (!tag(b, n, have, t.next, base, t, "field names")) return;
                if (t.type != miINT8) fail(base + t.data, "field names are not int8 text");
                if (len == 0 ? t.size != 0 : (t.size % len) != 0) {
                    fail(base + t.data, "field names of " + std::to_string(t.size) + " bytes are not a multiple of their length " +
                                            std::to_string(len));
                }
                if (t.data + t.size > have) fail(base + t.data, "field names cut off");
                const std::uint64_t fields = len == 0 ? 0 : t.size / len;
                pos = t.next;
                members(fields == 0 ? 0 : (elements > (std::uint64_t{1} << 62) / fields ? (std::uint64_t{1} << 62)
                                                                                          : elements * fields),
                        cls == mxSTRUCT ? "a struct" : "an object");
                return;
            }
            case mxSPARSE:
                // Row indices (nzmax of them), column starts, values: matio sizes its arrays by nzmax.
                if (!tag(b, n, have, pos, base, t, "row indices")) return;
                if (nzmax > t.size / 4) {
                    fail(base + t.data, "a sparse array declares " + std::to_string(nzmax) + " non-zeros; its row indices hold " +
                                            std::to_string(t.size / 4));
                }
                return;
            default:
                if (cls < mxCHAR || cls > mxUINT64) fail(base, "array class " + std::to_string(cls) + " is not read");
                for (int part = 0; part < (complex ? 2 : 1); ++part) {
                    if (!tag(b, n, have, pos, base, t, part == 0 ? "real part" : "imaginary part")) return;
                    const std::uint64_t each = typeBytes(t.type);
                    if (each == 0) fail(base + pos, "data of type " + std::to_string(t.type) + " is not numeric");
                    if (t.size / each < elements) {
                        fail(base + pos, "an array of " + std::to_string(elements) + " elements whose data holds " +
                                             std::to_string(t.size / each));
                    }
                    pos = t.next;
                }
                return;
        }
    }

private:
    // The tag at `pos` (normal or small data element format). False when it lies past `have`
    // but within `n` (the check ends there); an element that does not fit `n` is refused.
    bool tag(const unsigned char* b, std::uint64_t n, std::uint64_t have, std::uint64_t pos, std::uint64_t base, Tag& t,
             const char* what) const {
        if (pos + 8 > n) fail(base + pos, std::string(what) + " missing: the element ends");
        if (pos + 8 > have) return false;
        const std::uint32_t first = u32(b + pos);
        if ((first >> 16) != 0) {  // small data element: 2-byte size, 2-byte type, 4 bytes of data
            t.type = first & 0xffff;
            t.size = first >> 16;
            if (t.size > 4) fail(base + pos, std::string(what) + ": small element of " + std::to_string(t.size) + " bytes");
            t.data = pos + 4;
            t.next = pos + 8;
            return true;
        }
        t.type = first;
        t.size = u32(b + pos + 4);
        t.data = pos + 8;
        if (t.size > n - t.data) {
            fail(base + pos, std::string(what) + " of " + std::to_string(t.size) + " bytes; the element around it has " +
                                 std::to_string(n - t.data) + " left");
        }
        t.next = t.data + ((t.size + 7) & ~std::uint64_t{7});
        return true;
    }

    std::string path_;
    bool swap_;
};

struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
};

// A compressed variable inflated as a stream: its first bytes kept (all of them for a cell,
// struct or object, up to kMaxContainer), the total counted.
struct Inflated {
    std::vector<unsigned char> kept;
    std::uint64_t total = 0;
};

Inflated inflateElement(std::FILE* f, std::uint64_t size, std::uint64_t at, const Checker& check) {
    Inflated out;
    z_stream z{};
    if (inflateInit(&z) != Z_OK) check.fail(at, "zlib cannot start");
    std::unique_ptr<z_stream, int (*)(z_stream*)> guard(&z, inflateEnd);
    std::vector<unsigned char> in(1 << 16), buf(1 << 16);
    std::size_t keep = kPrefix;
    std::uint64_t left = size;
    int rc = Z_OK;
    while (rc != Z_STREAM_END) {
        if (z.avail_in == 0) {
            if (left == 0) break;  // the stream ends early: matio stops there too
            const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(left, in.size()));
            const std::size_t got = std::fread(in.data(), 1, want, f);
            if (got == 0) break;
            left -= got;
            z.next_in = in.data();
            z.avail_in = static_cast<uInt>(got);
        }
        z.next_out = buf.data();
        z.avail_out = static_cast<uInt>(buf.size());
        rc = inflate(&z, Z_NO_FLUSH);
        if (rc != Z_OK && rc != Z_STREAM_END) break;  // corrupt data: keep what inflated
        const std::size_t made = buf.size() - z.avail_out;
        out.total += made;
        if (out.kept.size() < keep) {
            out.kept.insert(out.kept.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(std::min(made, keep - out.kept.size())));
            if (out.kept.size() >= 24 && keep == kPrefix) {
                const std::uint32_t cls = check.u32(out.kept.data() + 16) & 0xff;
                if (cls == mxCELL || cls == mxSTRUCT || cls == mxOBJECT) keep = kMaxContainer;
            }
        }
        if (keep == kMaxContainer && out.total > kMaxContainer) {
            check.fail(at, "a compressed cell, struct or object inflates to more than " + std::to_string(kMaxContainer) +
                               " bytes");
        }
    }
    return out;
}

}  // namespace

void checkMatStructure(const std::string& path) {
    std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
    if (!file) throw std::invalid_argument(path + ": cannot open: " + std::strerror(errno));
    std::FILE* f = file.get();
    unsigned char header[128];
    if (std::fread(header, 1, sizeof header, f) != sizeof header) {
        throw std::invalid_argument(path + ": shorter than the 128-byte header of a MAT v5 file");
    }
    const bool swap = header[126] == 'M' && header[127] == 'I';
    if (!swap && !(header[126] == 'I' && header[127] == 'M')) {
        throw std::invalid_argument(path + ": no MAT v5 endian indicator at byte 126 (not a MAT v5 file)");
    }
    const unsigned version = swap ? (header[124] << 8 | header[125]) : (header[125] << 8 | header[124]);
    if (version == 0x0200) {
        throw std::invalid_argument(path + ": a MAT v7.3 (HDF5) file; recordings are MAT v5 (save with -v7 or -v6)");
    }
    if (version != 0x0100) {
        throw std::invalid_argument(path + ": byte 124: MAT version " + std::to_string(version) + " (0x0100 expected)");
    }
    if (std::fseek(f, 0, SEEK_END) != 0) throw std::invalid_argument(path + ": cannot seek: " + std::strerror(errno));
    const auto end = static_cast<std::uint64_t>(std::ftell(f));
    const Checker check(path, swap);
    std::uint64_t at = 128;
    std::vector<unsigned char> buf;
    while (at + 8 <= end) {
        if (std::fseek(f, static_cast<long>(at), SEEK_SET) != 0) check.fail(at, std::strerror(errno));
        unsigned char t[8];
        if (std::fread(t, 1, 8, f) != 8) check.fail(at, "cannot read the element's tag");
        const std::uint32_t type = check.u32(t);
        const std::uint64_t size = check.u32(t + 4);
        const std::uint64_t present = std::min(size, end - at - 8);
        if (type == miCOMPRESSED) {
            const Inflated z = inflateElement(f, present, at, check);
            if (z.kept.size() < 8) return;  // cut off before its tag: matio stops here
            const std::uint32_t inner = check.u32(z.kept.data());
            const std::uint64_t innerSize = check.u32(z.kept.data() + 4);
            if (inner != miMATRIX) check.fail(at, "a compressed element of type " + std::to_string(inner) + " (not a matrix)");
            check.matrix(z.kept.data() + 8, std::min(innerSize, z.total - 8), z.kept.size() - 8, at + 8, 0);
            at += 8 + size;  // compressed elements are not padded
        } else if (type == miMATRIX) {
            buf.resize(static_cast<std::size_t>(std::min<std::uint64_t>(present, kPrefix)));
            if (std::fread(buf.data(), 1, buf.size(), f) != buf.size()) check.fail(at, "cannot read");
            if (buf.size() >= 24 && present > buf.size()) {
                const std::uint32_t cls = check.u32(buf.data() + 8) & 0xff;
                if (cls == mxCELL || cls == mxSTRUCT || cls == mxOBJECT) {
                    if (present > kMaxContainer) {
                        check.fail(at, "a cell, struct or object of more than " + std::to_string(kMaxContainer) + " bytes");
                    }
                    buf.resize(static_cast<std::size_t>(present));
                    std::fseek(f, static_cast<long>(at + 8), SEEK_SET);
                    if (std::fread(buf.data(), 1, buf.size(), f) != buf.size()) check.fail(at, "cannot read");
                }
            }
            // A variable cut off by the end of the file is checked as far as it goes.
            check.matrix(buf.data(), size, buf.size(), at + 8, 0);
            at += 8 + ((size + 7) & ~std::uint64_t{7});
        } else {
            return;  // not a variable: matio's reading stops here, and so does the check
        }
    }
}

}  // namespace ehss::io
