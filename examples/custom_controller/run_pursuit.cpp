// The other way in: a program that links formation::core, registers the controller and
// runs a world, printing what it measured (and, with formation::render, a figure).
#include "pursuit.hpp"

#include <formation/run.hpp>
#include <formation/world_loader.hpp>
#ifdef HAVE_RENDER
#include <formation/render/image.hpp>
#include <formation/render/renderer.hpp>
#endif

#include <iostream>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: run_pursuit WORLD.yaml [FIGURE.png]\n";
    return 2;
  }
  pursuit::register_pursuit();
  try {
    const formation::World world = formation::load_world_file(argv[1]);
    const formation::Summary s = formation::run_world(world);
    std::cout << world.name << ": " << s.controller << ", reached goal: " << (s.reached_goal ? "yes" : "no")
              << ", robot-robot contacts: " << s.contacts_robot_robot << ", final shape error: "
              << (s.formation ? s.formation->shape_error_final : 0.0) << " m\n";
#ifdef HAVE_RENDER
    if (argc > 2) {
      formation::render::Renderer r(world);
      formation::render::write_png(argv[2], r.frame(formation::State::initial(world)));
    }
#endif
    return s.expect_passed ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}
