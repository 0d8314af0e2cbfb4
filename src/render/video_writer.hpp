#pragma once
// An MP4 (H.264) written by an ffmpeg child process fed raw frames through a pipe. The file
// appears under its name only when the video is closed and complete.
#include <sys/types.h>
#include <string>

namespace buoy {

class VideoWriter {
  public:
    // Starts ffmpeg; throws std::runtime_error when it cannot be found or started. Width and
    // height must be even (H.264's 4:2:0 colour).
    VideoWriter(const std::string& path, int width, int height, double fps);
    ~VideoWriter();  // closes (errors are dropped: call close() to see them)
    VideoWriter(const VideoWriter&) = delete;
    VideoWriter& operator=(const VideoWriter&) = delete;

    // RGBA pixels, top row first. Throws std::runtime_error when ffmpeg has stopped.
    void add_frame(const unsigned char* rgba);
    // Ends the stream, waits for ffmpeg and moves the finished file into place.
    void close();
    int frames() const { return frames_; }

  private:
    std::string path_, partial_path_;
    int width_, height_;
    int frames_ = 0;
    int pipe_fd_ = -1;
    pid_t child_ = -1;
};

// The ffmpeg on PATH, or an empty string.
std::string find_ffmpeg();

}  // namespace buoy
