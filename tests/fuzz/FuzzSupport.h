#pragma once
// What every harness shares: the input as a file (for the readers that take a path) and the
// one outcome a bad file may have besides success.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace ehss::fuzz {

// Longest error message a bad file may produce: a message quotes values capped at 80
// characters (model::kMaxQuotedChars), never a whole multi-kilobyte value.
constexpr std::size_t kMaxMessageChars = 1024;

inline std::string_view asText(const std::uint8_t* data, std::size_t size) {
    return {reinterpret_cast<const char*>(data), size};
}

// A private directory in /dev/shm (memory, not disk), removed at exit.
inline const std::filesystem::path& scratchDir() {
    static const std::filesystem::path dir = [] {
        std::filesystem::path d = std::filesystem::path("/dev/shm") / ("ehss-fuzz-" + std::to_string(getpid()));
        std::filesystem::create_directories(d);
        static const std::filesystem::path removeAtExit = d;
        std::atexit([] {
            std::error_code ec;
            std::filesystem::remove_all(removeAtExit, ec);
        });
        return d;
    }();
    return dir;
}

// Writes text to scratchDir()/name and returns the path.
inline std::string writeScratch(const std::string& name, std::string_view text) {
    const std::string path = (scratchDir() / name).string();
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) {
        std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
        std::abort();
    }
    return path;
}

// Runs parse. A std::invalid_argument (the program's "bad input", exit code 2) is a correct
// answer if its message is short; any other exception escapes to std::terminate, which
// libFuzzer reports as a crash with the input.
template <class Fn>
void expectSuccessOrBadInput(Fn&& parse) {
    try {
        parse();
    } catch (const std::invalid_argument& e) {
        const std::string_view m = e.what();
        if (m.size() > kMaxMessageChars) {
            std::fprintf(stderr, "fuzz: error message of %zu characters (limit %zu): %.300s...\n", m.size(),
                         kMaxMessageChars, e.what());
            std::abort();
        }
    }
}

}  // namespace ehss::fuzz
