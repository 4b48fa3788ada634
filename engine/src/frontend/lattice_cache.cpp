#include "mpbench/frontend/lattice_cache.hpp"

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <future>
#include <map>
#include <mutex>
#include <thread>

#include <unistd.h>

namespace mpb {
namespace {

constexpr char kMagic[8] = {'M', 'P', 'B', 'L', 'A', 'T', '0', '2'};

uint64_t fnv1a(const std::string& s) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

class Writer {
 public:
  explicit Writer(std::ofstream& out) : out_(out) {}
  template <typename T>
  void put(const T& v) {
    out_.write(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void put(const Eigen::Vector3d& v) {
    for (int k = 0; k < 3; ++k) put(v[k]);
  }
  void put(const Eigen::Vector3i& v) {
    for (int k = 0; k < 3; ++k) put(static_cast<int32_t>(v[k]));
  }

 private:
  std::ofstream& out_;
};

class Reader {
 public:
  explicit Reader(std::ifstream& in) : in_(in) {}
  template <typename T>
  T get() {
    T v{};
    in_.read(reinterpret_cast<char*>(&v), sizeof v);
    return v;
  }
  Eigen::Vector3d vec() {
    Eigen::Vector3d v;
    for (int k = 0; k < 3; ++k) v[k] = get<double>();
    return v;
  }
  Eigen::Vector3i ivec() {
    Eigen::Vector3i v;
    for (int k = 0; k < 3; ++k) v[k] = get<int32_t>();
    return v;
  }
  bool ok() const { return static_cast<bool>(in_); }

 private:
  std::ifstream& in_;
};

}  // namespace

std::filesystem::path lattice_cache_dir() {
  if (const char* d = std::getenv("MPBENCH_CACHE_DIR"); d && *d) return d;
  if (const char* d = std::getenv("XDG_CACHE_HOME"); d && *d)
    return std::filesystem::path(d) / "mpbench";
  if (const char* d = std::getenv("HOME"); d && *d)
    return std::filesystem::path(d) / ".cache" / "mpbench";
  return std::filesystem::temp_directory_path() / "mpbench-cache";
}

std::filesystem::path lattice_cache_file(const std::filesystem::path& dir,
                                         const LatticeParams& params) {
  char name[64];
  std::snprintf(name, sizeof name, "lattice-%016llx.bin",
                static_cast<unsigned long long>(fnv1a(params.key())));
  return dir / name;
}

bool save_lattice(const Lattice& lattice, const std::filesystem::path& file) {
  std::error_code ec;
  std::filesystem::create_directories(file.parent_path(), ec);
  // Unique per process, thread and call, so concurrent writers never share a temporary.
  static std::atomic<uint64_t> counter{0};
  const auto tmp = file.parent_path() /
                   (file.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
                    std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id())) + "." +
                    std::to_string(counter++));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return false;
    Writer w(out);
    out.write(kMagic, sizeof kMagic);
    const std::string key = lattice.params.key();
    w.put(static_cast<uint32_t>(key.size()));
    out.write(key.data(), static_cast<std::streamsize>(key.size()));
    w.put(lattice.dispersion);
    w.put(static_cast<uint32_t>(lattice.vertices.size()));
    for (const LatticeState& v : lattice.vertices) {
      w.put(v.p);
      w.put(v.v);
    }
    std::vector<const std::vector<LatticeEdge>*> lists;
    for (const auto& edges : lattice.edges) lists.push_back(&edges);
    lists.push_back(&lattice.start_edges);
    for (const auto* list : lists) {
      const auto& edges = *list;
      w.put(static_cast<uint32_t>(edges.size()));
      for (const LatticeEdge& e : edges) {
        w.put(static_cast<int32_t>(e.target));
        w.put(e.tile);
        w.put(e.primitive.p0);
        w.put(e.primitive.v0);
        w.put(e.primitive.c2);
        w.put(e.primitive.c3);
        w.put(e.primitive.duration);
        w.put(e.primitive.cost);
      }
    }
    out.flush();
    if (!out) {
      std::filesystem::remove(tmp, ec);
      return false;
    }
  }
  std::filesystem::rename(tmp, file, ec);
  if (ec) std::filesystem::remove(tmp, ec);
  return !ec;
}

std::optional<Lattice> load_lattice(const std::filesystem::path& file,
                                    const LatticeParams& params) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  Reader r(in);
  char magic[sizeof kMagic];
  in.read(magic, sizeof magic);
  if (!in || std::memcmp(magic, kMagic, sizeof kMagic) != 0) return std::nullopt;
  const std::string want = params.key();
  const auto key_size = r.get<uint32_t>();
  if (!r.ok() || key_size != want.size()) return std::nullopt;
  std::string key(key_size, '\0');
  in.read(key.data(), key_size);
  if (!in || key != want) return std::nullopt;

  Lattice lattice;
  lattice.params = params;
  lattice.dispersion = r.get<double>();
  const auto n = r.get<uint32_t>();
  if (!r.ok() || n != static_cast<uint32_t>(params.vertices)) return std::nullopt;
  lattice.vertices.resize(n);
  for (LatticeState& v : lattice.vertices) {
    v.p = r.vec();
    v.v = r.vec();
  }
  lattice.edges.resize(n);
  std::vector<std::vector<LatticeEdge>*> lists;
  for (auto& edges : lattice.edges) lists.push_back(&edges);
  lists.push_back(&lattice.start_edges);
  for (auto* list : lists) {
    auto& edges = *list;
    const auto m = r.get<uint32_t>();
    if (!r.ok() || m > n * 27u) return std::nullopt;
    edges.resize(m);
    for (LatticeEdge& e : edges) {
      e.target = r.get<int32_t>();
      e.tile = r.ivec();
      e.primitive.p0 = r.vec();
      e.primitive.v0 = r.vec();
      e.primitive.c2 = r.vec();
      e.primitive.c3 = r.vec();
      e.primitive.duration = r.get<double>();
      e.primitive.cost = r.get<double>();
      if (e.target < 0 || e.target >= static_cast<int>(n)) return std::nullopt;
    }
  }
  if (!r.ok()) return std::nullopt;
  return lattice;
}

std::shared_ptr<const Lattice> cached_lattice(const LatticeParams& params,
                                              const std::filesystem::path& dir) {
  using Future = std::shared_future<std::shared_ptr<const Lattice>>;
  static std::mutex mutex;
  static std::map<std::string, Future> memory;  // key: directory + parameters

  const std::string key = dir.string() + "\n" + params.key();
  std::promise<std::shared_ptr<const Lattice>> promise;
  Future future;
  bool builder = false;
  {
    std::lock_guard lock(mutex);
    if (auto it = memory.find(key); it != memory.end()) {
      future = it->second;
    } else {
      future = promise.get_future().share();
      memory.emplace(key, future);
      builder = true;
    }
  }
  // Others wait (outside the lock) for the first caller to load or build.
  if (!builder) return future.get();
  try {
    const auto file = lattice_cache_file(dir, params);
    std::shared_ptr<const Lattice> lattice;
    if (auto loaded = load_lattice(file, params)) {
      lattice = std::make_shared<const Lattice>(std::move(*loaded));
    } else {
      auto built = std::make_shared<const Lattice>(build_lattice(params));
      save_lattice(*built, file);
      lattice = built;
    }
    promise.set_value(lattice);
    return lattice;
  } catch (...) {
    // Waiting threads see the same exception; a later call tries again.
    promise.set_exception(std::current_exception());
    std::lock_guard lock(mutex);
    memory.erase(key);
    throw;
  }
}

}  // namespace mpb
