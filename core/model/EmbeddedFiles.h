#pragma once
// Resource files compiled into the core library (core/EmbedFiles.cmake generates the
// definitions from resources/ at build time): the built-in experiments
// ("experiments/harmonic.json", ...) and the default register map
// ("register-maps/virtual-rig.json"). The CLI, the GUI and any other front end read the same
// bytes as the copies installed to share/ehss-lab/.
#include <string_view>
#include <vector>

namespace ehss::model {

// The exact bytes of resources/NAME; empty if NAME is not embedded.
std::string_view embeddedFile(std::string_view name) noexcept;
// Every embedded NAME, in build order.
std::vector<std::string_view> embeddedFileNames();

}  // namespace ehss::model
