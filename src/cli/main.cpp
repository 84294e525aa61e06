// The `edwards` command line: a thin layer over the library.
#include <iostream>

#include <CLI/CLI.hpp>

#include "edwards/core/Version.hpp"

int main(int argc, char** argv) {
    CLI::App app{"edwards: statistical mechanics of jammed granular matter"};
    app.set_version_flag("--version", std::string(edwards::version) + " (" + edwards::git_hash + ")");
    app.require_subcommand(0, 1);
    CLI11_PARSE(app, argc, argv);
    if (app.get_subcommands().empty()) std::cout << app.help();
    return 0;
}
