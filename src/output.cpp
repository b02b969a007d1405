#include "output.hpp"

#include "file_mode.hpp"

#include <formation/run.hpp>

#include <charconv>
#include <cmath>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace formation::detail {

void append_number(std::string& out, double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

namespace {

// The "step,t," that begins every row of the CSV files.
void append_step_time(std::string& out, std::int64_t step, double t) {
  out += std::to_string(step);
  out += ',';
  append_number(out, t);
  out += ',';
}

}  // namespace

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

TrajectoryWriter::TrajectoryWriter(std::FILE* f, const World& w) : f_(f) {
  for (const Robot& r : w.robots) {
    names_.push_back(csv_field(r.name));
    headings_ = headings_ || r.model.heading();
    wheels_ = wheels_ || r.model.type == ModelType::DifferentialDrive;
  }
  std::fputs(wheels_     ? "step,t,robot,x,y,vx,vy,ux,uy,theta,omega,wheel_left,wheel_right\n"
             : headings_ ? "step,t,robot,x,y,vx,vy,ux,uy,theta,omega\n"
                         : "step,t,robot,x,y,vx,vy,ux,uy\n",
             f_);
}

void TrajectoryWriter::step(const StepView& v) {
  if (!v.recorded) return;
  const State& s = v.state;
  const std::vector<Vec2>& u = v.commands;
  buf_.clear();
  std::string prefix;
  append_step_time(prefix, s.step, s.time);
  for (std::size_t i = 0; i < names_.size(); ++i) {
    buf_ += prefix;
    buf_ += names_[i];
    for (double x : {s.position[i].x(), s.position[i].y(), s.velocity[i].x(), s.velocity[i].y(), u[i].x(), u[i].y()}) {
      buf_ += ',';
      append_number(buf_, x);
    }
    if (headings_) {
      // The heading within (-pi, pi]; Box2D's angle runs on past a turn.
      buf_ += ',';
      append_number(buf_, std::atan2(std::sin(s.heading[i]), std::cos(s.heading[i])));
      buf_ += ',';
      append_number(buf_, s.angular_velocity[i]);
      if (wheels_)
        for (double x : {s.wheel_left[i], s.wheel_right[i]}) {
          buf_ += ',';
          append_number(buf_, x);
        }
    }
    buf_ += '\n';
  }
  write_checked(f_, buf_);
}

void write_checked(std::FILE* f, const std::string& bytes) {
  if (bytes.empty()) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size() || std::ferror(f))
    throw OutputError(std::string("cannot write an output file: ") + std::strerror(errno) +
                      " (stopped at once; nothing is kept)");
}

ClearanceWriter::ClearanceWriter(std::FILE* f) : f_(f) { std::fputs("step,t,robot_robot,robot_obstacle\n", f_); }

void ClearanceWriter::step(const StepView& v) {
  if (!v.recorded) return;
  const Clearances& c = v.clearances;
  buf_.clear();
  append_step_time(buf_, v.state.step, v.state.time);
  if (std::isfinite(c.robot_robot)) append_number(buf_, c.robot_robot);
  buf_ += ',';
  if (std::isfinite(c.robot_obstacle)) append_number(buf_, c.robot_obstacle);
  buf_ += '\n';
  write_checked(f_, buf_);
}

SafetyWriter::SafetyWriter(std::FILE* f) : f_(f) {
  std::fputs("step,t,interventions,infeasible,max_correction,min_barrier\n", f_);
}

void SafetyWriter::step(const StepView& v) {
  if (!v.recorded || !v.safety) return;
  const SafetyStep& k = *v.safety;
  buf_.clear();
  append_step_time(buf_, v.state.step, v.state.time);
  buf_ += std::to_string(k.interventions) + ',' + std::to_string(k.infeasible) + ',';
  append_number(buf_, k.max_correction);
  buf_ += ',';
  if (std::isfinite(k.min_barrier)) append_number(buf_, k.min_barrier);
  buf_ += '\n';
  write_checked(f_, buf_);
}

FormationWriter::FormationWriter(std::FILE* f) : f_(f) { std::fputs("step,t,shape_error,tracking_error,theta\n", f_); }

void FormationWriter::step(const StepView& v) {
  if (!v.recorded) return;
  buf_.clear();
  append_step_time(buf_, v.state.step, v.state.time);
  append_number(buf_, *v.shape_error);
  buf_ += ',';
  append_number(buf_, *v.tracking_error);
  buf_ += ',';
  append_number(buf_, v.reference.theta);
  buf_ += '\n';
  write_checked(f_, buf_);
}

ReferenceWriter::ReferenceWriter(std::FILE* f) : f_(f) { std::fputs("step,t,x,y,theta,virtual\n", f_); }

void ReferenceWriter::step(const StepView& v) {
  if (!v.recorded) return;
  buf_.clear();
  append_step_time(buf_, v.state.step, v.state.time);
  for (double x : {v.reference.position.x(), v.reference.position.y(), v.reference.theta}) {
    append_number(buf_, x);
    buf_ += ',';
  }
  buf_ += v.reference.virtual_body ? "1\n" : "0\n";
  write_checked(f_, buf_);
}

SlotWriter::SlotWriter(std::FILE* f, const World& w) : f_(f) {
  for (const Robot& r : w.robots) names_.push_back(csv_field(r.name));
  std::fputs("step,t,robot,x,y\n", f_);
}

void SlotWriter::step(const StepView& v) {
  if (!v.recorded) return;
  buf_.clear();
  std::string prefix;
  append_step_time(prefix, v.state.step, v.state.time);
  for (std::size_t i = 0; i < v.reference.slots.size() && i < names_.size(); ++i) {
    if (!v.team.member.empty() && !v.team.member[i]) continue;
    buf_ += prefix;
    buf_ += names_[i];
    buf_ += ',';
    append_number(buf_, v.reference.slots[i].x());
    buf_ += ',';
    append_number(buf_, v.reference.slots[i].y());
    buf_ += '\n';
  }
  write_checked(f_, buf_);
}

EscapeWriter::EscapeWriter(std::FILE* f) : f_(f) { std::fputs("step,t,x,y,radius\n", f_); }

void EscapeWriter::step(const StepView& v) {
  buf_.clear();
  for (; written_ < v.virtual_obstacles.size(); ++written_) {
    const Obstacle& o = v.virtual_obstacles[written_];
    append_step_time(buf_, v.state.step, v.state.time);
    for (double x : {o.position.x(), o.position.y()}) {
      append_number(buf_, x);
      buf_ += ',';
    }
    append_number(buf_, o.radius);
    buf_ += '\n';
  }
  write_checked(f_, buf_);
}

ObstacleWriter::ObstacleWriter(std::FILE* f, const World& w) : f_(f) {
  for (const Obstacle& o : w.obstacles) names_.push_back(csv_field(o.name));
  buf_ = "step,t,obstacle,x,y,present\n";
}

void ObstacleWriter::step(const StepView& v) {
  if (!v.recorded) return;
  const State& s = v.state;
  for (std::size_t k : v.world.dynamic_obstacles) {
    buf_ += std::to_string(s.step);
    buf_ += ',';
    append_number(buf_, s.time);
    buf_ += ',' + names_[k] + ',';
    append_number(buf_, s.obstacle_position[k].x());
    buf_ += ',';
    append_number(buf_, s.obstacle_position[k].y());
    buf_ += s.has_obstacle(k) ? ",1\n" : ",0\n";
  }
  if (buf_.size() > (1u << 16) || v.last) {
    write_checked(f_, buf_);
    buf_.clear();
  }
}

NetworkWriter::NetworkWriter(std::FILE* f) : f_(f) { buf_ = "step,t,edges,components,lambda2\n"; }

void NetworkWriter::step(const StepView& v) {
  if (!v.network) return;
  buf_ += std::to_string(v.state.step);
  buf_ += ',';
  append_number(buf_, v.state.time);
  buf_ += ',' + std::to_string(v.network->edges) + ',' + std::to_string(v.network->components) + ',';
  append_number(buf_, v.network->lambda2);
  buf_ += '\n';
  if (buf_.size() > (1u << 16) || v.last) {
    write_checked(f_, buf_);
    buf_.clear();
  }
}

std::string events_csv(const std::vector<EventRecord>& events) {
  std::string out = "step,t,event,subject,detail\n";
  for (const EventRecord& e : events) {
    out += std::to_string(e.step);
    out += ',';
    append_number(out, e.t);
    out += ',' + e.event + ',' + csv_field(e.subject) + ',' + csv_field(e.detail) + '\n';
  }
  return out;
}

std::string contacts_csv(const World& w, const std::vector<Contact>& contacts) {
  std::string out = "step,t,a,b,kind,shape\n";
  for (const Contact& c : contacts) {
    append_step_time(out, c.step, static_cast<double>(c.step) * w.time.dt);
    out += csv_field(w.robots[c.a].name) + "," + csv_field(name_of_b(w, c));
    out += c.kind == ContactKind::RobotRobot ? ",robot-robot,disc\n"
                                             : std::string(",robot-obstacle,") + shape_name(w.obstacles[c.b].shape) + "\n";
  }
  return out;
}

}  // namespace formation::detail

namespace formation {

fs::path first_missing(const fs::path& p) {
  std::error_code ec;
  fs::path missing;
  for (fs::path q = fs::absolute(p, ec); !q.empty() && !fs::exists(q, ec); q = q.parent_path()) {
    missing = q;
    if (q == q.parent_path()) break;
  }
  return missing;
}

void remove_made_folders(const fs::path& inner, const fs::path& created) {
  std::error_code ec;
  if (created.empty()) return;
  for (fs::path p = inner; p.string().size() >= created.string().size(); p = p.parent_path())
    if (!fs::remove(p, ec)) break;
}

OutputDir::OutputDir(const std::string& dir, bool force, const std::string& option) : dir_(dir) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw OutputError(option + " " + dir + ": exists and is not a folder");
    if (!force && !fs::is_empty(dir, ec))
      throw OutputError(option + " " + dir + ": folder exists and is not empty; pass --force to write into it");
  } else {
    created_ = first_missing(dir);
    if (!fs::create_directories(dir, ec) || ec)
      throw OutputError(option + " " + dir + ": cannot create folder: " + ec.message());
  }
}

OutputDir::~OutputDir() {
  if (committed_) return;
  for (Pending& p : files_) {
    if (p.file) std::fclose(p.file);
    std::remove(p.temp.c_str());
  }
  std::error_code ec;
  remove_made_folders(fs::absolute(dir_, ec), created_);
}

namespace {

// A new temporary file for `final_path`, in its folder: a fresh name made by mkstemp
// (O_CREAT | O_EXCL), never a file or a planted symlink that was there before. Its name
// goes into `temp`.
std::FILE* open_temp_beside(const fs::path& final_path, std::string& temp) {
  temp = (final_path.parent_path() / ("." + final_path.filename().string() + ".partial-XXXXXX")).string();
  const int fd = ::mkstemp(temp.data());
  if (fd < 0) throw OutputError("cannot write into " + final_path.parent_path().string() + ": " + std::strerror(errno));
  ::fchmod(fd, detail::new_file_mode());  // mkstemp makes 0600; an output gets what the umask allows
  std::FILE* f = ::fdopen(fd, "wb");
  if (!f) {
    const int err = errno;
    ::close(fd);
    std::remove(temp.c_str());
    throw OutputError("cannot write " + temp + ": " + std::strerror(err));
  }
  return f;
}

}  // namespace

void write_file_atomically(const fs::path& path, const std::string& bytes) {
  std::string temp;
  std::FILE* f = open_temp_beside(path, temp);
  try {
    detail::write_checked(f, bytes);
  } catch (...) {
    std::fclose(f);
    std::remove(temp.c_str());
    throw;
  }
  const bool closed = std::fclose(f) == 0;
  if (!closed || std::rename(temp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(temp.c_str());
    throw OutputError("cannot write " + path.string() + ": " + why);
  }
}

std::FILE* OutputDir::open(const std::string& name) {
  Pending p;
  p.final_path = (fs::path(dir_) / name).string();
  p.file = open_temp_beside(p.final_path, p.temp);
  files_.push_back(p);
  return p.file;
}

void OutputDir::add(const std::string& name, const std::string& bytes) {
  std::fwrite(bytes.data(), 1, bytes.size(), open(name));
}

void OutputDir::commit() {
  for (Pending& p : files_) {
    const bool ok = std::fflush(p.file) == 0 && !std::ferror(p.file);
    const int closed = std::fclose(p.file);
    p.file = nullptr;
    if (!ok || closed != 0) throw OutputError("cannot write " + p.final_path + ": " + std::strerror(errno));
  }
  // Every place is checked before any file is replaced, so a commit that cannot finish
  // replaces none (a folder where a file goes would fail its rename half-way).
  std::error_code ec;
  for (const Pending& p : files_) {
    const fs::file_status st = fs::symlink_status(p.final_path, ec);
    if (fs::exists(st) && !fs::is_regular_file(st) && !fs::is_symlink(st))
      throw OutputError("cannot write " + p.final_path + ": something other than a file is in its place");
  }
  for (Pending& p : files_)
    if (std::rename(p.temp.c_str(), p.final_path.c_str()) != 0)
      throw OutputError("cannot rename into " + p.final_path + ": " + std::strerror(errno));
  committed_ = true;
}

}  // namespace formation
