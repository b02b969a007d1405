#include <formation/render/frame_sequence.hpp>

#include <formation/run.hpp>

#include "files.hpp"
#include "file_mode.hpp"
#include "work_queue.hpp"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace fs = std::filesystem;

namespace formation::render {

using detail::first_missing;
using detail::remove_made_folders;

namespace {

std::string frame_name(std::int64_t k) {
  char b[32];
  std::snprintf(b, sizeof b, "frame_%06lld.png", static_cast<long long>(k));
  return b;
}

bool is_frame_name(const std::string& n) {
  if (n.size() < 16 || n.rfind("frame_", 0) != 0 || n.compare(n.size() - 4, 4, ".png") != 0) return false;
  for (std::size_t i = 6; i + 4 < n.size(); ++i)
    if (n[i] < '0' || n[i] > '9') return false;
  return true;
}

void write_file(const std::string& path, const void* data, std::size_t size) {
  if (const int err = detail::write_bytes(path, data, size))
    throw OutputError("cannot write " + path + ": " + std::strerror(err));
}

}  // namespace

struct FrameSequence::Impl {
  struct Job {
    std::int64_t index;
    Image image;
  };
  fs::path dir, staging, created;  // created: the first folder we made, removed again on failure
  bool force;
  PngOptions png;
  std::int64_t pushed = 0;
  std::vector<std::pair<std::string, std::string>> extra_files;
  bool committed = false;
  bool prepared = false;
  detail::WorkQueue<Job> queue;

  Impl(const std::string& d, bool f, const PngOptions& p, int threads)
      : dir(d), force(f), png(p),
        queue(std::max(1, threads), 2 * static_cast<std::size_t>(std::max(1, threads)),
              [this](Job& job) {
                const std::vector<std::uint8_t> bytes = encode_png(job.image, png);
                write_file((staging / frame_name(job.index)).string(), bytes.data(), bytes.size());
              }) {
    std::error_code ec;
    if (fs::exists(dir, ec)) {
      if (!fs::is_directory(dir, ec)) throw OutputError("--frames " + d + ": exists and is not a folder");
      if (!force && !fs::is_empty(dir, ec))
        throw OutputError("--frames " + d + ": folder exists and is not empty; pass --force to replace its frames");
    }
  }

  // Made at the first frame, not before, so that an --out folder checked for emptiness
  // after this sequence was set up does not see it. A fresh folder of mkdtemp's (0700,
  // a name nobody chose), never one found at a predictable name: a folder or symlink
  // planted there beforehand would have received the frames.
  void ensure_staging() {
    if (!staging.empty()) return;
    std::error_code ec;
    const fs::path absolute = fs::absolute(dir, ec);
    const fs::path parent = absolute.parent_path();
    created = first_missing(parent);
    fs::create_directories(parent, ec);
    if (ec) throw OutputError("--frames " + dir.string() + ": cannot create " + parent.string() + ": " + ec.message());
    std::string name = (parent / ("." + absolute.filename().string() + ".frames-partial-XXXXXX")).string();
    if (!::mkdtemp(name.data()))
      throw OutputError("--frames " + dir.string() + ": cannot create a folder in " + parent.string() + ": " +
                        std::strerror(errno));
    staging = name;
  }

  ~Impl() {
    queue.close();
    if (committed) return;
    std::error_code ec;
    if (staging.empty()) return;
    fs::remove_all(staging, ec);
    remove_made_folders(staging.parent_path(), created);
  }

  void raise_if_failed() {
    if (auto e = queue.error()) throw OutputError(*e);
  }

  void prepare() {
    if (prepared) return;
    queue.close();
    raise_if_failed();
    ensure_staging();
    for (const auto& [name, contents] : extra_files) {
      const fs::path staged = staging / name;
      write_file(staged.string(), contents.data(), contents.size());
    }
    prepared = true;
  }

  void commit() {
    prepare();
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw OutputError("--frames " + dir.string() + ": cannot create folder: " + ec.message());
    if (force)
      for (const fs::directory_entry& e : fs::directory_iterator(dir, ec))
        if (is_frame_name(e.path().filename().string())) fs::remove(e.path(), ec);
    for (std::int64_t k = 0; k < pushed; ++k) {
      fs::rename(staging / frame_name(k), dir / frame_name(k), ec);
      if (ec) throw OutputError("cannot move " + frame_name(k) + " into " + dir.string() + ": " + ec.message());
    }
    for (const auto& entry : extra_files) {
      const std::string& name = entry.first;
      fs::rename(staging / name, dir / name, ec);
      if (ec) throw OutputError("cannot move " + name + " into " + dir.string() + ": " + ec.message());
    }
    fs::remove(staging, ec);
    committed = true;
  }
};

FrameSequence::FrameSequence(const std::string& dir, bool force, const PngOptions& png, int threads)
    : impl_(std::make_unique<Impl>(dir, force, png, threads)) {}
FrameSequence::~FrameSequence() = default;

void FrameSequence::push(Image frame) {
  if (impl_->committed) throw OutputError("frame pushed after commit");
  impl_->ensure_staging();
  if (!impl_->queue.push({impl_->pushed, std::move(frame)})) impl_->raise_if_failed();
  ++impl_->pushed;
}
std::int64_t FrameSequence::count() const { return impl_->pushed; }
void FrameSequence::add_file(const std::string& name, const std::string& contents) {
  impl_->extra_files.emplace_back(name, contents);
}
void FrameSequence::prepare() { impl_->prepare(); }
void FrameSequence::commit() { impl_->commit(); }

// ---- video ----------------------------------------------------------------------------

std::string find_ffmpeg() {
  const char* path = std::getenv("PATH");
  if (!path) return "";
  std::string all = path;
  for (std::size_t start = 0; start <= all.size();) {
    const std::size_t end = std::min(all.find(':', start), all.size());
    const std::string folder = all.substr(start, end - start);
    const std::string candidate = (folder.empty() ? std::string(".") : folder) + "/ffmpeg";
    if (::access(candidate.c_str(), X_OK) == 0 && fs::is_regular_file(candidate)) return candidate;
    start = end + 1;
  }
  return "";
}

struct VideoWriter::Impl {
  std::string path, temp;
  std::vector<std::string> args;
  fs::path created;  // the first folder made for the video, removed again on failure
  bool committed = false;
  bool prepared = false;
  pid_t pid = -1;
  int pipe_fd = -1;
  detail::WorkQueue<Image> queue;

  Impl(const std::string& p, int width, int height, double fps, bool force)
      : path(p), queue(1, 3, [this](Image& image) { write_all(image); }) {
    const std::string ffmpeg = find_ffmpeg();
    if (ffmpeg.empty())
      throw RenderError("--video needs ffmpeg, which is not on PATH (Debian: apt-get install ffmpeg); "
                        "--frames works without it");
    std::error_code ec;
    if (fs::exists(path, ec) && !force) throw OutputError("--video " + path + ": exists; pass --force to replace it");
    char size[64], rate[32];
    std::snprintf(size, sizeof size, "%dx%d", width, height);
    std::snprintf(rate, sizeof rate, "%g", fps);
    args = {ffmpeg, "-nostdin", "-hide_banner", "-loglevel", "error", "-y",
            "-f", "rawvideo", "-pix_fmt", "rgba", "-s", size, "-framerate", rate,
            "-i", "-", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2",
            "-c:v", "libx264", "-preset", "veryfast", "-crf", "18", "-pix_fmt", "yuv420p",
            "-fflags", "+bitexact", "-flags:v", "+bitexact", "-map_metadata", "-1",
            "-movflags", "+faststart", ""};  // the output: start() makes it
  }

  // ffmpeg starts with the first frame, so that an --out folder checked for emptiness
  // after this writer was set up does not see its file.
  void start() {
    if (pid > 0) return;
    std::error_code ec;
    const fs::path fp = fs::absolute(path, ec);
    const fs::path folder = fp.parent_path();
    created = first_missing(folder);
    fs::create_directories(folder, ec);
    if (ec) throw OutputError("--video " + path + ": cannot create " + folder.string() + ": " + ec.message());
    // The temporary video: a file of mkstemps' (O_EXCL, a name nobody chose), which ffmpeg
    // writes through /proc/self/fd/N, the descriptor it inherits: whatever is renamed or
    // planted at the name meanwhile, ffmpeg writes this file and no other.
    const std::string ext = fp.extension().string();
    std::string name = (folder / ("." + fp.stem().string() + ".partial-XXXXXX" + ext)).string();
    const int out = ::mkstemps(name.data(), static_cast<int>(ext.size()));
    if (out < 0) throw OutputError("--video " + path + ": cannot create a file in " + folder.string() + ": " +
                                   std::strerror(errno));
    ::fchmod(out, formation::detail::new_file_mode());  // mkstemps makes 0600; the umask decides
    temp = name;
    // That name has no extension to choose the container by: name it, from the video's.
    std::string format = "mp4";
    for (const auto& [e, f] : {std::pair<const char*, const char*>{".mov", "mov"}, {".mkv", "matroska"},
                               {".avi", "avi"}, {".webm", "webm"}, {".m4v", "mp4"}})
      if (ext == e) format = f;
    args.back() = "-f";
    args.push_back(format);
    args.push_back("/proc/self/fd/" + std::to_string(out));
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    int fds[2];
    if (::pipe(fds) != 0) throw RenderError(std::string("cannot start ffmpeg: ") + std::strerror(errno));
    ::fcntl(fds[1], F_SETFD, FD_CLOEXEC);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
    posix_spawn_file_actions_addclose(&actions, fds[0]);
    const int rc = posix_spawn(&pid, args[0].c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[0]);
    ::close(out);  // ffmpeg has its own copy
    if (rc != 0) {
      ::close(fds[1]);
      pid = -1;
      throw RenderError("cannot start " + args[0] + ": " + std::strerror(rc));
    }
    pipe_fd = fds[1];
    std::signal(SIGPIPE, SIG_IGN);  // a dying ffmpeg makes write() fail instead of killing us
  }

  void write_all(const Image& image) {
    const std::uint8_t* p = image.rgba.data();
    std::size_t left = image.rgba.size();
    while (left > 0) {
      const ssize_t n = ::write(pipe_fd, p, left);
      if (n < 0 && errno == EINTR) continue;
      // ffmpeg started, so this is the video not being written (a full disk, say): an
      // output error, not a renderer that cannot work here.
      if (n <= 0) throw OutputError(std::string("ffmpeg stopped taking frames: ") + std::strerror(errno));
      p += n;
      left -= static_cast<std::size_t>(n);
    }
  }

  // Closes the pipe and waits; true if ffmpeg exited 0.
  bool finish_ffmpeg() {
    if (pipe_fd >= 0) ::close(pipe_fd);
    pipe_fd = -1;
    if (pid < 0) return false;
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    pid = -1;
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
  }

  ~Impl() {
    if (committed) return;
    if (pid > 0) ::kill(pid, SIGTERM);
    queue.close();
    finish_ffmpeg();
    if (temp.empty()) return;
    std::remove(temp.c_str());
    remove_made_folders(fs::path(temp).parent_path(), created);
  }

  void prepare() {
    if (prepared) return;
    start();  // a video of no frames still gets its (empty) file
    queue.close();
    if (auto e = queue.error()) throw OutputError(*e);
    if (!finish_ffmpeg()) throw OutputError("ffmpeg failed to write " + path + " (its message is above)");
    prepared = true;
  }

  void commit() {
    prepare();
    if (std::rename(temp.c_str(), path.c_str()) != 0)
      throw OutputError("cannot move the video to " + path + ": " + std::strerror(errno));
    committed = true;
  }
};

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps, bool force)
    : impl_(std::make_unique<Impl>(path, width, height, fps, force)) {}
VideoWriter::~VideoWriter() = default;

void VideoWriter::push(Image frame) {
  impl_->start();
  if (!impl_->queue.push(std::move(frame))) throw OutputError(*impl_->queue.error());
}
void VideoWriter::prepare() { impl_->prepare(); }
void VideoWriter::commit() { impl_->commit(); }

}  // namespace formation::render
