// `sca`: command-line front end of the library. Each subcommand lives in its own cmd_*.cpp.
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "sca/errors.hpp"
#include "tools/cli.hpp"

namespace {

void printUsage(std::ostream& out) {
  out << "usage: sca COMMAND [ARGS...]   (sca COMMAND --help for details)\n\ncommands:\n";
  for (const auto& c : sca::cli::commands()) {
    out << "  " << c.name << std::string(c.name.size() < 12 ? 12 - c.name.size() : 1, ' ') << c.summary << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    printUsage(std::cerr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    printUsage(std::cout);
    return 0;
  }
  const sca::cli::Command* command = nullptr;
  for (const auto& c : sca::cli::commands())
    if (c.name == name) command = &c;
  if (!command) {
    std::cerr << "sca: unknown command '" << name << "' (see sca --help)\n";
    return 2;
  }
  try {
    const sca::cli::ParsedArgs args = sca::cli::parseArgs(*command, std::vector<std::string>(argv + 2, argv + argc));
    if (args.flags.count("help")) {
      sca::cli::printHelp(*command, std::cout);
      return 0;
    }
    return command->run(args, std::cout);
  } catch (const sca::cli::UsageError& e) {
    std::cerr << "sca " << name << ": " << e.what() << "\n";
    return 2;
  } catch (const sca::ModelError& e) {
    std::cerr << "sca " << name << ": error: " << e.what() << "\n";
    return 1;
  } catch (const std::invalid_argument& e) {
    std::cerr << "sca " << name << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "sca " << name << ": error: " << e.what() << "\n";
    return 1;
  }
}
