#pragma once
// The one boundary between JSON files and the rest of the program: every reader of a JSON file
// (parameter files, experiments, sweep shards, register maps, setups) reads and parses it here,
// so a bad file is always reported as JsonError (std::invalid_argument, exit code 2) naming the
// file, the position or key and the problem, never as a raw library or stream message.
//
// Before nlohmann parses the text, a scan checks the nesting depth (kMaxJsonDepth) and that
// every number fits a double, with line and column, so no file can exhaust the stack in a
// recursive reader nor reach the library's own number-overflow exception.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include <nlohmann/json.hpp>

namespace ehss::model {

class JsonError : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

// Deepest nesting of arrays and objects a file may have (the deepest real file has 4 levels).
constexpr std::size_t kMaxJsonDepth = 64;
// Characters of a bad value quoted in a message; longer values end with "...".
constexpr std::size_t kMaxQuotedChars = 80;

// text cut to kMaxQuotedChars characters, with "..." if it was longer.
std::string quoteCapped(std::string_view text);
// A JSON value for a message: its compact dump, capped.
std::string quoteJson(const nlohmann::json& value);

// The most a text file this program reads whole may hold (experiments, parameter files, setups,
// register maps, shards, reference CSV): a path such as /dev/zero or a wrong file of gigabytes
// is refused at this size instead of filling memory.
constexpr std::size_t kMaxTextFileBytes = std::size_t{256} << 20;

// "" when path is a regular file (after symbolic links), or names nothing yet and newPath is
// Allowed; else why not, to follow "PATH ": "is a named pipe (FIFO), not a regular file" (a
// socket, a character or block device, a directory), "does not exist": open() on a pipe
// blocks until a writer comes, a device reads without end. The files the command line reads
// and records go through it.
enum class NewPath { Refused, Allowed };
std::string notRegularFileProblem(const std::string& path, NewPath newPath);

// A whole file as text; what names the kind of file. JsonError "PATH: ..." (std::invalid_argument)
// when it is missing, not a regular file, unreadable (the reason from errno) or larger than
// maxBytes.
std::string readTextFile(const std::string& path, const std::string& what, std::size_t maxBytes = kMaxTextFileBytes);

// Reads and parses a whole file; what names the kind of file ("parameter file"). Throws
// JsonError "PATH: ..." when the path cannot be read (missing, a directory, an I/O error) or
// the text is not JSON (with line and column), too deep, has a number that overflows a double
// or has content after the value.
nlohmann::json readJsonFile(const std::string& path, const std::string& what);
// The same for text already in memory; sourceName prefixes every message.
nlohmann::json parseJsonText(std::string_view text, const std::string& sourceName);

// Turns a nlohmann::json::exception escaping a reader (a value of the wrong type the reader did
// not check) into JsonError "sourceName: problem", without the library's "[json.exception...]".
template <class Fn>
decltype(auto) withJsonErrors(const std::string& sourceName, Fn&& fn) {
    try {
        return std::forward<Fn>(fn)();
    } catch (const nlohmann::json::exception& e) {
        std::string m = e.what();
        if (const auto close = m.find("] "); m.rfind("[json.exception.", 0) == 0 && close != std::string::npos) {
            m.erase(0, close + 2);
        }
        throw JsonError(sourceName + ": " + quoteCapped(m));
    }
}

// Typed access to an optional member of object obj; where is the object's name in messages
// ("file.json: reference"). A member of another type throws JsonError naming where, key, the
// expected type and the value.
std::string optionalString(const nlohmann::json& obj, const char* key, const std::string& def,
                           const std::string& where);
bool optionalBool(const nlohmann::json& obj, const char* key, bool def, const std::string& where);

}  // namespace ehss::model
