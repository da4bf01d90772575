// remesh: command-line front end of libremesh.
#include "cli.hpp"
#include "interrupt.hpp"

#include <iostream>
#include <vector>

int main(int argc, char** argv) {
    using namespace remesh::cli;
    install_signal_handlers();
    CLI::App app{"remesh: tetrahedral mesh quality, conversion and improvement (libremesh)"};
    app.require_subcommand(1);
    std::vector<Command> commands = {register_quality(app), register_convert(app), register_improve(app), register_deform(app)};
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "remesh: error: " << e.what() << "\n(run 'remesh --help' for usage)\n";
        return kBadInput;
    }
    for (const auto& c : commands)
        if (c.app->parsed()) return guarded(c.run);
    return kBadInput;
}
