#pragma once
// A small tmpfs mounted on a directory for one test and unmounted by the destructor: a real
// full filesystem, so writes fail with ENOSPC exactly as on a full data partition (short
// writes, the file not extended, fclose/fflush errors), and the space is shared by every file
// on it (a chunked MAT recording and its consolidation). No loop device or image file.
// RLIMIT_FSIZE would need no root but is not the same failure: EFBIG ("File too large") and
// SIGXFSZ, a limit per file rather than for the disk.
// Needs root (CAP_SYS_ADMIN): without it mounted() is false and error() says why; the test
// must then fail with that message, not skip (a full-disk test that skips proves nothing).
#include <cerrno>
#include <cstring>
#include <string>

#include <sys/mount.h>

namespace ehss::test {

class ScopedTmpfs {
public:
    // size as tmpfs takes it: "200k", "12m".
    ScopedTmpfs(const std::string& dir, const std::string& size) : dir_(dir) {
        const std::string opts = "size=" + size + ",mode=0700";
        if (::mount("tmpfs", dir.c_str(), "tmpfs", MS_NOSUID | MS_NODEV | MS_NOEXEC, opts.c_str()) == 0) {
            mounted_ = true;
        } else {
            error_ = "cannot mount a " + size + " tmpfs on " + dir + " (" + std::strerror(errno) +
                     "): this full-disk test needs root or CAP_SYS_ADMIN";
        }
    }
    ~ScopedTmpfs() {
        if (mounted_ && ::umount2(dir_.c_str(), 0) != 0) ::umount2(dir_.c_str(), MNT_DETACH);
    }
    ScopedTmpfs(const ScopedTmpfs&) = delete;
    ScopedTmpfs& operator=(const ScopedTmpfs&) = delete;

    bool mounted() const { return mounted_; }
    const std::string& error() const { return error_; }

private:
    std::string dir_;
    bool mounted_ = false;
    std::string error_;
};

}  // namespace ehss::test
