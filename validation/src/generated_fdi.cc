#include "anfis/validation/generated_fdi.h"

#include <dlfcn.h>
#include <stdlib.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <new>
#include <sstream>
#include <vector>

#include "anfis/codegen/emitter.h"
#include "anfis/core/fdi/fdi_config.h"
#include "anfis/core/fdi/fdi_observers.h"
#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/subprocess.h"

#ifndef ANFIS_RUNTIME_INCLUDE_DIR
#error "ANFIS_RUNTIME_INCLUDE_DIR: the runtime headers' folder, set by validation/CMakeLists.txt"
#endif

namespace anfis::validation {

namespace {

constexpr int kShimAbi = 1;

// The six characters mkdtemp(3) requires at the end of its template and replaces.
constexpr char kMkdtempSuffix[] = "XXXXXX";

// The C shim compiled with the generated code: create, initialise and step the generated
// FdiSystem in memory the host provides, in double at the interface.
constexpr char kShim[] =
    R"(// The campaign's shim over the generated FDI (validation/src/generated_fdi.cc).
#include <cstddef>
#include <new>

#include "fdi_tables.h"

namespace {
using S = anfis_fdi::Scalar;
using System = anfis_fdi::Fdi;
}  // namespace

extern "C" {
int anfis_campaign_abi() { return 1; }
std::size_t anfis_campaign_size() { return sizeof(System); }
std::size_t anfis_campaign_align() { return alignof(System); }
const void* anfis_campaign_tables() { return &anfis_fdi::kFdiTables; }
void anfis_campaign_construct(void* memory) { new (memory) System(); }
void anfis_campaign_destroy(void* system) { static_cast<System*>(system)->~System(); }
int anfis_campaign_init(void* system, const void* tables, const double* h, double u1,
                        double u2) {
  const S hs[3] = {static_cast<S>(h[0]), static_cast<S>(h[1]), static_cast<S>(h[2])};
  return static_cast<System*>(system)->Init(
             *static_cast<const ::anfis::runtime::FdiTables<S>*>(tables), hs,
             static_cast<S>(u1), static_cast<S>(u2)) == ::anfis::runtime::FdiInitStatus::kOk
             ? 1
             : 0;
}
void anfis_campaign_step(void* system, const ::anfis::runtime::FdiInput<double>* in,
                         ::anfis::runtime::FdiOutput<double>* out) {
  ::anfis::runtime::FdiInput<S> x{};
  for (int i = 0; i < 3; ++i) x.h_cm[i] = static_cast<S>(in->h_cm[i]);
  x.u1_seen_pct = static_cast<S>(in->u1_seen_pct);
  x.u2_seen_pct = static_cast<S>(in->u2_seen_pct);
  x.u1_loop_ma = static_cast<S>(in->u1_loop_ma);
  x.h3_ref_cm = static_cast<S>(in->h3_ref_cm);
  *out = ::anfis::runtime::ConvertFdiOutput<double, S>(static_cast<System*>(system)->Step(x));
}
}
)";

struct Shim {
  int (*abi)();
  std::size_t (*size)();
  std::size_t (*align)();
  const void* (*tables)();
  void (*construct)(void*);
  void (*destroy)(void*);
  int (*init)(void*, const void*, const double*, double, double);
  void (*step)(void*, const runtime::FdiInput<double>*, runtime::FdiOutput<double>*);
};

template <typename F>
void Symbol(void* lib, const char* name, F* f, const std::string& where) {
  void* p = ::dlsym(lib, name);
  if (p == nullptr) throw Error(where, std::string("the shim has no ") + name);
  *f = reinterpret_cast<F>(p);
}

// One generated FDI in the loop: the system in aligned memory of its own, the tables copied.
template <typename T>
class GeneratedLoopFdi : public LoopFdi {
 public:
  GeneratedLoopFdi(const Shim& shim, const runtime::FdiTables<T>& tables)
      : shim_(shim), tables_(tables) {
    memory_ = ::operator new(shim_.size(), std::align_val_t(shim_.align()));
    shim_.construct(memory_);
  }
  ~GeneratedLoopFdi() override {
    shim_.destroy(memory_);
    ::operator delete(memory_, std::align_val_t(shim_.align()));
  }
  GeneratedLoopFdi(const GeneratedLoopFdi&) = delete;
  GeneratedLoopFdi& operator=(const GeneratedLoopFdi&) = delete;
  bool Init(const double h_cm[3], double u1_pct, double u2_pct) override {
    return shim_.init(memory_, &tables_, h_cm, u1_pct, u2_pct) == 1;
  }
  runtime::FdiOutput<double> Step(const runtime::FdiInput<double>& in) override {
    runtime::FdiOutput<double> out{};
    shim_.step(memory_, &in, &out);
    return out;
  }
  double u2_held_pct() const override { return static_cast<double>(tables_.params.u2_held_pct); }

 private:
  Shim shim_;
  runtime::FdiTables<T> tables_;
  void* memory_ = nullptr;
};

class GeneratedFactory : public CampaignFdiFactory {
 public:
  GeneratedFactory(const std::string& models_dir, const std::string& fdi_path,
                   const std::string& scalar, bool quiet)
      : config_(LoadFdiConfig(fdi_path)), float_(scalar == "float") {
    if (scalar != "double" && scalar != "float") {
      throw Error("--generated", "\"" + scalar + "\" is not double or float");
    }
    const FdiObserverSet set = FdiObserverSet::Load(models_dir, config_.sample_time_s,
                                                    config_.band_min_cm, config_.band_max_cm);
    codegen::EmitOptions options;
    options.scalar = float_ ? codegen::Scalar::kFloat : codegen::Scalar::kDouble;
    const codegen::EmitSummary emitted = codegen::EmitFdi(set, config_, options);

    // A fresh folder from mkdtemp(3), which replaces the template's trailing six characters.
    const std::string pattern =
        (std::filesystem::temp_directory_path() / (std::string("anfis-campaign-") + kMkdtempSuffix))
            .string();
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    if (::mkdtemp(buf.data()) == nullptr) {
      throw Error("--generated", "cannot create a work folder from " + pattern);
    }
    dir_ = buf.data();
    try {
      Build(emitted, quiet);
    } catch (...) {
      std::error_code ignored;
      std::filesystem::remove_all(dir_, ignored);
      throw;
    }
  }
  ~GeneratedFactory() override {
    if (lib_ != nullptr) ::dlclose(lib_);
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  GeneratedFactory(const GeneratedFactory&) = delete;
  GeneratedFactory& operator=(const GeneratedFactory&) = delete;

  std::unique_ptr<LoopFdi> Make(double u2_held_pct) const override {
    if (float_) {
      runtime::FdiTables<float> t = *static_cast<const runtime::FdiTables<float>*>(shim_.tables());
      t.params.u2_held_pct = static_cast<float>(u2_held_pct);
      return std::make_unique<GeneratedLoopFdi<float>>(shim_, t);
    }
    runtime::FdiTables<double> t = *static_cast<const runtime::FdiTables<double>*>(shim_.tables());
    t.params.u2_held_pct = u2_held_pct;
    return std::make_unique<GeneratedLoopFdi<double>>(shim_, t);
  }
  const runtime::FdiParameters<double>& params() const override { return config_.params; }

 private:
  void Build(const codegen::EmitSummary& emitted, bool quiet) {
    codegen::WriteEmitted(emitted, dir_);
    WriteFileAtomically(dir_ + "/campaign_shim.cc", kShim);
    const char* cxx_env = std::getenv("CXX");
    const std::string cxx_name = cxx_env != nullptr && *cxx_env != '\0' ? cxx_env : "c++";
    const std::string cxx = FindProgram(cxx_name);
    if (cxx.empty()) {
      throw Error("--generated", "no C++ compiler (\"" + cxx_name +
                                     "\", from $CXX or the default c++) to build the generated "
                                     "code; install g++ or set CXX");
    }
    const char* inc_env = std::getenv("ANFIS_RUNTIME_INCLUDE");
    const std::string include =
        inc_env != nullptr && *inc_env != '\0' ? inc_env : ANFIS_RUNTIME_INCLUDE_DIR;
    if (!std::filesystem::exists(include + "/anfis/runtime/fdi_system.h")) {
      throw Error("--generated", "the runtime headers are not in " + include +
                                     " (set ANFIS_RUNTIME_INCLUDE to the folder holding "
                                     "anfis/runtime/)");
    }
    const std::string library = dir_ + "/libanfis_campaign_fdi.so";
    const std::string messages = dir_ + "/compiler.log";
    const std::vector<std::string> args = {"-std=c++17",
                                           "-O2",
                                           "-fPIC",
                                           "-shared",
                                           "-fno-exceptions",
                                           "-fno-rtti",
                                           "-Wall",
                                           "-Wextra",
                                           "-Wpedantic",
                                           "-Wshadow",
                                           "-Wconversion",
                                           "-Wno-sign-conversion",
                                           "-Werror",
                                           "-I" + dir_,
                                           "-I" + include,
                                           dir_ + "/fdi.cc",
                                           dir_ + "/campaign_shim.cc",
                                           "-o",
                                           library};
    if (!quiet) {
      std::fprintf(stderr, "campaign: compiling the generated %s FDI (%s) ...\n",
                   float_ ? "float" : "double", cxx.c_str());
    }
    const std::string failed = RunProgram(cxx, args, messages, "--generated");
    if (!failed.empty()) {
      throw Error("--generated", "the compiler failed on the generated code (" + failed +
                                     "): " + MessageExcerpt(ReadFile(messages)));
    }
    lib_ = ::dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (lib_ == nullptr) {
      const char* why = ::dlerror();
      throw Error("--generated", std::string("cannot load the generated code: ") +
                                     (why != nullptr ? why : "dlopen failed"));
    }
    const std::string where = "--generated: " + library;
    Symbol(lib_, "anfis_campaign_abi", &shim_.abi, where);
    Symbol(lib_, "anfis_campaign_size", &shim_.size, where);
    Symbol(lib_, "anfis_campaign_align", &shim_.align, where);
    Symbol(lib_, "anfis_campaign_tables", &shim_.tables, where);
    Symbol(lib_, "anfis_campaign_construct", &shim_.construct, where);
    Symbol(lib_, "anfis_campaign_destroy", &shim_.destroy, where);
    Symbol(lib_, "anfis_campaign_init", &shim_.init, where);
    Symbol(lib_, "anfis_campaign_step", &shim_.step, where);
    if (shim_.abi() != kShimAbi) throw Error(where, "the shim's interface version differs");
  }

  FdiConfig config_;
  bool float_;
  std::string dir_;
  void* lib_ = nullptr;
  Shim shim_{};
};

}  // namespace

std::unique_ptr<CampaignFdiFactory> MakeGeneratedCampaignFdi(const std::string& models_dir,
                                                             const std::string& fdi_path,
                                                             const std::string& scalar,
                                                             bool quiet) {
  return std::make_unique<GeneratedFactory>(models_dir, fdi_path, scalar, quiet);
}

}  // namespace anfis::validation
