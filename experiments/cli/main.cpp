// pickopt: the command line of the pickopt framework. Every subcommand fills an Output that is printed
// only when it succeeds; errors are typed exceptions turned into one clear message and a non-zero exit.
#include <fmt/core.h>

#include <iostream>

#include "pickopt/core/errors.hpp"
#include "pickopt/experiments/cli.hpp"

#ifndef PICKOPT_VERSION
#define PICKOPT_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  CLI::App app{"pickopt: optimisation research framework for robotic fruit picking.\n"
               "Without a subcommand it runs the embedded default experiment and prints its table."};
  app.set_version_flag("--version", std::string("pickopt ") + PICKOPT_VERSION);
  app.require_subcommand(0, 1);
  pickopt::cli::Output out;
  pickopt::cli::add_robots_command(app, out);
  pickopt::cli::add_fk_command(app, out);
  pickopt::cli::add_ik_command(app, out);
  pickopt::cli::add_workspace_command(app, out);
  pickopt::cli::add_calibrate_command(app, out);
  pickopt::cli::add_transform_command(app, out);
  pickopt::cli::add_handeye_command(app, out);
  pickopt::cli::add_solve_command(app, out);
  pickopt::cli::add_solvers_command(app, out);
  pickopt::cli::add_bench_command(app, out);
  pickopt::cli::add_run_command(app, out);
  try {
    app.parse(argc, argv);
    if (app.get_subcommands().empty()) pickopt::cli::run_default(out);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const pickopt::InputError& e) {
    std::cerr << "pickopt: error: " << e.what() << "\n";
    return 2;
  } catch (const pickopt::InfeasibleError& e) {
    std::cerr << "pickopt: cannot do this: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "pickopt: internal error: " << e.what() << "\n";
    return 4;
  }
  std::cout << out.text;
  return 0;
}
