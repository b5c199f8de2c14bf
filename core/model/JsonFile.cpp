#include "model/JsonFile.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <vector>

#include "model/Number.h"

namespace ehss::model {

namespace {

std::string position(std::size_t line, std::size_t column) {
    return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// One pass over the text outside strings: nesting depth and numbers that overflow a double.
// Anything else malformed is left to the parser, which reports it with its position.
void scan(std::string_view text, const std::string& src) {
    std::size_t depth = 0, line = 1, column = 1;
    bool inString = false;
    for (std::size_t i = 0; i < text.size(); ++i, ++column) {
        const char c = text[i];
        if (c == '\n') {
            ++line;
            column = 0;
            inString = false;  // the parser refuses a raw newline in a string anyway
            continue;
        }
        if (inString) {
            if (c == '\\') {
                ++i;
                ++column;
            } else if (c == '"') {
                inString = false;
            }
            continue;
        }
        if (c == '"') {
            inString = true;
        } else if (c == '[' || c == '{') {
            if (++depth > kMaxJsonDepth) {
                throw JsonError(src + ": " + position(line, column) + ": nesting deeper than " +
                                std::to_string(kMaxJsonDepth) + " levels of arrays and objects");
            }
        } else if (c == ']' || c == '}') {
            if (depth > 0) --depth;
        } else if (c == '-' || (c >= '0' && c <= '9')) {
            std::size_t end = i;
            while (end < text.size() && (std::string_view("+-.eE").find(text[end]) != std::string_view::npos ||
                                         (text[end] >= '0' && text[end] <= '9'))) {
                ++end;
            }
            const std::string_view token = text.substr(i, end - i);
            double v = 0.0;
            if (toNumber(token, v) == NumberStatus::OutOfRange) {  // JSON's syntax is nlohmann's to check
                throw JsonError(src + ": " + position(line, column) + ": number '" + quoteCapped(token) + "'" +
                                " does not fit a double (magnitudes 2.2e-308 to 1.8e308, or 0)");
            }
            column += end - i - 1;
            i = end - 1;
        }
    }
}

}  // namespace

std::string quoteCapped(std::string_view text) {
    if (text.size() <= kMaxQuotedChars) return std::string(text);
    return std::string(text.substr(0, kMaxQuotedChars)) + "...";
}

std::string quoteJson(const nlohmann::json& value) {
    return quoteCapped(value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

nlohmann::json parseJsonText(std::string_view text, const std::string& sourceName) {
    scan(text, sourceName);
    try {
        return nlohmann::json::parse(text);  // strict: content after the value is an error
    } catch (const nlohmann::json::parse_error& e) {
        // "[json.exception.parse_error.101] parse error at line 3, column 5: syntax error ..."
        std::string m = e.what();
        if (const auto at = m.find(" at line "); at != std::string::npos) m.erase(0, at + 4);
        // The library's sentence is kept whole; only a long "last read" token makes it long.
        if (m.size() > 3 * kMaxQuotedChars) m = m.substr(0, 3 * kMaxQuotedChars) + "...";
        throw JsonError(sourceName + ": not valid JSON: " + m);
    } catch (const nlohmann::json::exception& e) {
        throw JsonError(sourceName + ": not valid JSON: " + quoteCapped(e.what()));
    }
}

std::string notRegularFileProblem(const std::string& path, NewPath newPath) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);  // follows symbolic links
    if (st.type() == fs::file_type::not_found) {
        return newPath == NewPath::Allowed ? std::string() : "does not exist";
    }
    const char* kind = nullptr;
    switch (st.type()) {
        case fs::file_type::regular: return {};
        case fs::file_type::fifo: kind = "a named pipe (FIFO)"; break;
        case fs::file_type::socket: kind = "a socket"; break;
        case fs::file_type::character: kind = "a character device"; break;
        case fs::file_type::block: kind = "a block device"; break;
        case fs::file_type::directory: kind = "a directory"; break;
        default: kind = ec ? nullptr : "not a file"; break;
    }
    if (!kind) return "cannot be examined: " + ec.message();
    return std::string("is ") + kind + ", not a regular file";
}

std::string readTextFile(const std::string& path, const std::string& what, std::size_t maxBytes) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
        throw JsonError(path + ": cannot read the " + what + ": it is a directory");
    }
    // Before open(): a named pipe would block it until a writer comes.
    if (std::string p = notRegularFileProblem(path, NewPath::Allowed); !p.empty()) {
        throw JsonError(path + ": cannot read the " + what + ": it " + p);
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) throw JsonError(path + ": cannot open the " + what + " for reading: " + std::strerror(errno));
    std::string text;
    std::vector<char> buf(1 << 16);
    try {
        while (in.read(buf.data(), static_cast<std::streamsize>(buf.size())) || in.gcount() > 0) {
            const auto n = static_cast<std::size_t>(in.gcount());
            if (text.size() + n > maxBytes) {
                throw JsonError(path + ": the " + what + " is larger than " + std::to_string(maxBytes >> 20) +
                                " MB, the most that is read");
            }
            text.append(buf.data(), n);
        }
    } catch (const JsonError&) {
        throw;
    } catch (const std::exception& e) {
        throw JsonError(path + ": cannot read the " + what + " (" + quoteCapped(e.what()) + ")");
    }
    if (in.bad()) throw JsonError(path + ": cannot read the " + what);
    return text;
}

nlohmann::json readJsonFile(const std::string& path, const std::string& what) {
    return parseJsonText(readTextFile(path, what), path);
}

std::string optionalString(const nlohmann::json& obj, const char* key, const std::string& def,
                           const std::string& where) {
    if (!obj.contains(key)) return def;
    const auto& v = obj.at(key);
    if (!v.is_string()) {
        throw JsonError(where + ": '" + key + "' must be a string, got " + std::string(v.type_name()) + " " +
                        quoteJson(v));
    }
    return v.get<std::string>();
}

bool optionalBool(const nlohmann::json& obj, const char* key, bool def, const std::string& where) {
    if (!obj.contains(key)) return def;
    const auto& v = obj.at(key);
    if (!v.is_boolean()) {
        throw JsonError(where + ": '" + key + "' must be true or false, got " + std::string(v.type_name()) + " " +
                        quoteJson(v));
    }
    return v.get<bool>();
}

}  // namespace ehss::model
