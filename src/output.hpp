#pragma once
// Output files: each written aside under a temporary name and renamed into place only
// when the run has completed, so a file is whole or absent.

#include <formation/clearance.hpp>
#include <formation/output_dir.hpp>
#include <formation/recorder.hpp>
#include <formation/simulation.hpp>
#include <formation/state.hpp>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace formation::detail {

// Writes all of `bytes` to f, or throws OutputError with the system's reason (a full
// disk, a file-size limit) the moment a write fails.
void write_checked(std::FILE* f, const std::string& bytes);

// Shortest text that reads back as the same double.
void append_number(std::string& out, double v);

// trajectory.csv: step,t,robot,x,y,vx,vy,ux,uy on the recorded states, then theta,omega
// with a heading model, and wheel_left,wheel_right with differential_drive.
class TrajectoryWriter : public Recorder {
 public:
  TrajectoryWriter(std::FILE* f, const World& w);
  void step(const StepView& v) override;

 private:
  std::FILE* f_;
  std::vector<std::string> names_;
  std::string buf_;
  bool headings_ = false, wheels_ = false;
};

// clearances.csv: the smallest gaps in each recorded state, empty where there is no
// such pair (the gap is then infinite).
class ClearanceWriter : public Recorder {
 public:
  explicit ClearanceWriter(std::FILE* f);
  void step(const StepView& v) override;

 private:
  std::FILE* f_;
  std::string buf_;
};

// safety.csv (docs/safety.md): step,t,interventions,infeasible,max_correction,min_barrier
// on the recorded states, with a safety filter only (min_barrier empty without a cbf row).
class SafetyWriter : public Recorder {
 public:
  explicit SafetyWriter(std::FILE* f);
  void step(const StepView& v) override;

 private:
  std::FILE* f_;
  std::string buf_;
};

// formation.csv: step,t,shape_error,tracking_error,theta on the recorded states.
class FormationWriter : public Recorder {
 public:
  explicit FormationWriter(std::FILE* f);
  void step(const StepView& v) override;

 private:
  std::FILE* f_;
  std::string buf_;
};

// reference.csv: step,t,x,y,theta,virtual on the recorded states: the strategy's
// reference body (the leader, the virtual body or the centroid) and the formation's
// angle; virtual is 1 for a virtual body or leader. With a formation block only.
class ReferenceWriter : public Recorder {
 public:
  explicit ReferenceWriter(std::FILE* f);
  void step(const StepView& v) override;

 private:
  std::FILE* f_;
  std::string buf_;
};

// slots.csv: step,t,robot,x,y on the recorded states, each member's slot r_i in the
// world. With a formation block only.
class SlotWriter : public Recorder {
 public:
  SlotWriter(std::FILE* f, const World& w);
  void step(const StepView& v) override;

 private:
  std::FILE* f_;
  std::vector<std::string> names_;
  std::string buf_;
};

// escapes.csv: step,t,x,y,radius, a row for each escape disc when a stall places it
// (stall.escape: virtual_obstacle only).
class EscapeWriter : public Recorder {
 public:
  explicit EscapeWriter(std::FILE* f);
  void step(const StepView& v) override;

 private:
  std::FILE* f_;
  std::size_t written_ = 0;
  std::string buf_;
};

// events.csv: step,t,event,subject,detail, one row per record.
std::string events_csv(const std::vector<EventRecord>& events);

// network.csv: step,t,edges,components,lambda2 on the recorded states.
class NetworkWriter : public Recorder {
 public:
  explicit NetworkWriter(std::FILE* f);
  void step(const StepView& v) override;

 private:
  std::FILE* f_;
  std::string buf_;
};

// obstacles.csv: step,t,obstacle,x,y,present for every dynamic obstacle (moving, added
// or removed) on the recorded states; the header alone when there is none.
class ObstacleWriter : public Recorder {
 public:
  ObstacleWriter(std::FILE* f, const World& w);
  void step(const StepView& v) override;

 private:
  std::FILE* f_;
  std::vector<std::string> names_;
  std::string buf_;
};

std::string contacts_csv(const World& w, const std::vector<Contact>& contacts);

// A name as one CSV field (quoted where it must be).
std::string csv_field(const std::string& s);

}  // namespace formation::detail
