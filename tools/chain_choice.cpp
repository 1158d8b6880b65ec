// The animation chain's options shared by the subcommands (see commands.hpp).
#include "commands.hpp"

namespace celkit::cli {

void ChainChoice::add_option(CLI::App& command)
{
    command.add_option("--extrapolation", extrapolation, "texture coordinates where nothing was carried: harmonic or thin-plate")
        ->check(CLI::IsMember({"harmonic", "thin-plate"}))
        ->capture_default_str();
}

track::SequenceParams ChainChoice::params() const
{
    track::SequenceParams sp;
    sp.extrapolation = extrapolation == "thin-plate" ? track::Extrapolation::thin_plate : track::Extrapolation::harmonic;
    return sp;
}

}  // namespace celkit::cli
