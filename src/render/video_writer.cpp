#include "render/video_writer.hpp"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace buoy {

std::string find_ffmpeg() {
    const char* path = std::getenv("PATH");
    std::string dirs = path ? path : "/usr/bin:/bin";
    size_t start = 0;
    while (start <= dirs.size()) {
        const size_t end = std::min(dirs.find(':', start), dirs.size());
        const std::string candidate = dirs.substr(start, end - start) + "/ffmpeg";
        if (end > start && access(candidate.c_str(), X_OK) == 0) return candidate;
        start = end + 1;
    }
    return {};
}

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps)
    : path_(path), partial_path_(path + ".part"), width_(width), height_(height) {
    if (width % 2 || height % 2)
        throw std::runtime_error(path + ": video size " + std::to_string(width) + "x" +
                                 std::to_string(height) + " must be even in both directions");
    const std::string ffmpeg = find_ffmpeg();
    if (ffmpeg.empty())
        throw std::runtime_error(path +
                                 ": writing MP4 needs ffmpeg, which is not on PATH (Debian "
                                 "package ffmpeg), or render PNG frames into a folder instead");
    // A write into a pipe whose reader died must fail with EPIPE, not kill us.
    std::signal(SIGPIPE, SIG_IGN);
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error(path + ": pipe: " + std::strerror(errno));
    fcntl(fds[1], F_SETFD, FD_CLOEXEC);
    const std::string size = std::to_string(width) + "x" + std::to_string(height);
    char rate[32];
    std::snprintf(rate, sizeof rate, "%.6g", fps);
    std::vector<std::string> args{
        ffmpeg,      "-nostdin",   "-hide_banner", "-loglevel", "error",      "-y",
        "-f",        "rawvideo",   "-pix_fmt",     "rgba",      "-s",         size,
        "-r",        rate,         "-i",           "pipe:0",    "-c:v",       "libx264",
        "-preset",   "veryfast",   "-crf",         "20",        "-pix_fmt",   "yuv420p",
        "-movflags", "+faststart", "-f",           "mp4",       partial_path_};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[0], 0);
    posix_spawn_file_actions_addclose(&actions, fds[0]);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    // Its own process group: Ctrl-C reaches only us, and we finish the file properly.
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&attributes, 0);
    const int rc =
        posix_spawn(&child_, ffmpeg.c_str(), &actions, &attributes, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attributes);
    ::close(fds[0]);
    if (rc != 0) {
        ::close(fds[1]);
        child_ = -1;
        throw std::runtime_error(path + ": cannot start " + ffmpeg + ": " + std::strerror(rc));
    }
    pipe_fd_ = fds[1];
}

VideoWriter::~VideoWriter() {
    try {
        close();
    } catch (const std::exception&) {
    }
}

void VideoWriter::add_frame(const unsigned char* rgba) {
    if (pipe_fd_ < 0) throw std::runtime_error(path_ + ": the video is already closed");
    size_t left = size_t(width_) * size_t(height_) * 4;
    const unsigned char* p = rgba;
    while (left > 0) {
        const ssize_t n = write(pipe_fd_, p, left);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0)
            throw std::runtime_error(path_ + ": ffmpeg stopped taking frames (" +
                                     std::strerror(errno) + ")");
        p += n;
        left -= size_t(n);
    }
    ++frames_;
}

void VideoWriter::close() {
    if (pipe_fd_ >= 0) ::close(pipe_fd_), pipe_fd_ = -1;
    if (child_ < 0) return;
    int status = 0;
    while (waitpid(child_, &status, 0) < 0 && errno == EINTR) {
    }
    child_ = -1;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        std::error_code ec;
        std::filesystem::remove(partial_path_, ec);
        throw std::runtime_error(path_ + ": ffmpeg failed (exit status " +
                                 std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                                 ")");
    }
    std::error_code ec;
    std::filesystem::rename(partial_path_, path_, ec);
    if (ec) throw std::runtime_error(path_ + ": cannot move the finished video: " + ec.message());
}

}  // namespace buoy
