// formation._render: frames and figures (the renderer, OSMesa), imported by formation's
// render(), figure() and frames() on first use. World and State are formation._core's.
#include <formation/render/image.hpp>
#include <formation/render/record.hpp>
#include <formation/render/renderer.hpp>
#include <formation/shape.hpp>
#include <formation/state.hpp>
#include <formation/world.hpp>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cmath>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace py = pybind11;
using namespace formation;

PYBIND11_MODULE(_render, m) {
  m.doc() = "formation's renderer (use the formation package, not this module)";
  py::module_::import("formation._core");  // World and State
  auto image_array = [](const render::Image& img) {
    py::array_t<std::uint8_t> a({img.height, img.width, 3});
    std::uint8_t* d = a.mutable_data();
    for (std::size_t p = 0; p < static_cast<std::size_t>(img.width) * img.height; ++p)
      std::memcpy(d + 3 * p, &img.rgba[4 * p], 3);
    return a;
  };
  auto options = [](int width, int height, const std::string& title) {
    render::RenderOptions o;
    o.width = width;
    o.height = height;
    o.title = title;
    return o;
  };
  m.def("render", [=](std::shared_ptr<World> w, const State& s, int width, int height, const std::string& title) {
    render::Image img;
    {
      py::gil_scoped_release release;
      render::Renderer r(*w, options(width, height, title));
      img = r.frame(s);
    }
    return image_array(img);
  });
  m.def("heat_map", [=](std::shared_ptr<World> w, const State& s, std::size_t robot, int width, int height,
                        std::optional<std::array<double, 2>> goal, std::optional<std::vector<std::size_t>> members,
                        std::optional<std::size_t> leader, std::optional<std::array<double, 2>> virtual_leader,
                        const std::vector<std::array<double, 3>>& escapes) {
    // Every number the picture is drawn from is finite (a NaN disc crashed the renderer).
    for (const auto& e : escapes)
      if (!std::isfinite(e[0]) || !std::isfinite(e[1]) || !std::isfinite(e[2]) || !(e[2] > 0))
        throw py::value_error("an escape disc must be finite (x, y, radius) with radius > 0");
    for (const auto& p : {goal, virtual_leader})
      if (p && (!std::isfinite((*p)[0]) || !std::isfinite((*p)[1]))) throw py::value_error("goal and virtual_leader must be finite");
    render::HeatMap h;
    {
      py::gil_scoped_release release;
      render::RenderOptions o = options(width, height, "");
      o.heatmap_robot = robot;
      render::Renderer r(*w, o);
      render::Overlay overlay;
      Vec2 g;
      if (goal) {
        g = Vec2((*goal)[0], (*goal)[1]);
        overlay.goal = &g;
      }
      // The team that faults left, as run_world's controller would hold it (the Python
      // wrapper has checked the indices).
      Team team = Team::whole(w->robots.size(), leader ? *leader : w->leader);
      if (members) {
        team.member.assign(w->robots.size(), 0);
        for (std::size_t i : *members) team.member[i] = 1;
        team.count = members->size();
        team.faulted = team.count < w->robots.size();
      }
      if (virtual_leader) {
        team.virtual_leader = true;
        team.virtual_position = Vec2((*virtual_leader)[0], (*virtual_leader)[1]);
      }
      if (members || leader || virtual_leader) overlay.team = &team;
      std::vector<Obstacle> discs;
      for (const auto& e : escapes) {
        Obstacle d;
        d.name = "escape";
        d.position = Vec2(e[0], e[1]);
        d.radius = e[2];
        discs.push_back(d);
      }
      if (!discs.empty()) overlay.virtual_obstacles = &discs;
      h = r.heat_map(s, overlay);
    }
    py::array_t<float> a({h.height, h.width});
    std::memcpy(a.mutable_data(), h.value.data(), h.value.size() * sizeof(float));
    return py::make_tuple(a, py::make_tuple(h.area[0], h.area[2], h.area[1], h.area[3]));
  });
  m.def("figure", [=](std::shared_ptr<World> w, const std::vector<double>& at, const std::string& out, int width,
                      int height, const std::string& title, double dpi) {
    render::Image img;
    {
      py::gil_scoped_release release;
      img = render::run_figure(*w, at, options(width, height, title));
      if (!out.empty()) {
        render::PngOptions png;
        png.compression = 9;
        png.dpi = dpi;
        render::write_png(out, img, png);
      }
    }
    return image_array(img);
  });
  m.def("frames", [=](std::shared_ptr<World> w, const std::string& frames_dir, const std::string& video, std::int64_t every,
                      bool force, int width, int height) {
    render::FrameOutput f;
    f.frames_dir = frames_dir;
    f.video_path = video;
    f.every = every;
    f.force = force;
    f.render = options(width, height, "");
    py::gil_scoped_release release;
    return render::run_recorded(*w, {}, f).frames;
  });
  py::register_exception<render::RenderError>(m, "RenderError", PyExc_RuntimeError);
  py::register_exception<render::RenderOptionError>(m, "RenderOptionError", PyExc_ValueError);
}
