#pragma once
// Where dispersion lattices live between runs. Building one takes seconds, so it is done once
// per parameter set and kept on disk, keyed by a hash of LatticeParams::key(), in
// $MPBENCH_CACHE_DIR, else $XDG_CACHE_HOME/mpbench, else ~/.cache/mpbench. Files are written to
// a unique temporary name and renamed into place (atomic on POSIX), so concurrent threads and
// processes never see a half-written library; a file whose stored key differs from the wanted
// one (hash collision, old format, corruption) is ignored and rebuilt. An in-process cache on top
// hands every thread the same immutable lattice and builds each parameter set once.
#include <filesystem>
#include <memory>
#include <optional>

#include "mpbench/frontend/lattice.hpp"

namespace mpb {

std::filesystem::path lattice_cache_dir();
std::filesystem::path lattice_cache_file(const std::filesystem::path& dir,
                                         const LatticeParams& params);

// Binary, little-endian as the machine writes it; exact (doubles stored bit for bit).
bool save_lattice(const Lattice& lattice, const std::filesystem::path& file);
std::optional<Lattice> load_lattice(const std::filesystem::path& file, const LatticeParams& params);

// The lattice for `params`: from memory, else from `dir`, else built and saved there. A failed
// save (read-only disk) is not an error: the lattice is still returned.
std::shared_ptr<const Lattice> cached_lattice(const LatticeParams& params,
                                              const std::filesystem::path& dir);
inline std::shared_ptr<const Lattice> cached_lattice(const LatticeParams& params) {
  return cached_lattice(params, lattice_cache_dir());
}

}  // namespace mpb
