#include "mdp/distributed/session.hpp"

#include <mpi.h>
#include <petscsys.h>

#include <cstdlib>
#include <new>
#include <string>

#include "mdp/distributed/gather.hpp"
#include "mdp/distributed/petsc_check.hpp"
#include "mdp/model/error.hpp"

namespace mdp::distributed {

namespace {

// The message of the first PETSc error since the last check: PETSc's own handler would print a
// traceback on every rank; this one only keeps the text for the exception.
std::string& petsc_message() {
  static std::string message;
  return message;
}

PetscErrorCode record_petsc_error(MPI_Comm, int, const char* function, const char*,
                                  PetscErrorCode code, PetscErrorType type, const char* message,
                                  void*) {
  if (type == PETSC_ERROR_INITIAL) {
    petsc_message() = message && *message ? message : "";
    if (function && *function) petsc_message() += std::string(" (in ") + function + ")";
  }
  return code;
}

}  // namespace

namespace detail {

void check(PetscErrorCode code, const char* call) {
  if (code == 0) return;
  std::string text = petsc_message();
  petsc_message().clear();
  if (text.empty()) {
    const char* generic = nullptr;
    PetscErrorMessage(code, &generic, nullptr);
    text = generic ? generic : "error " + std::to_string(code);
  }
  throw Error("PETSc: " + text + " [" + call + "]");
}

}  // namespace detail

Session::Session(const std::vector<std::string>& petsc_options) {
  // PETSc reads options from an argv; the first entry is the program name. `-options_left no`
  // keeps a debug build of PETSc from printing its own warning: unused options are reported
  // once, by the caller, through unused_options().
  static std::vector<std::string> storage;
  storage = {"mdplab"};
  storage.insert(storage.end(), petsc_options.begin(), petsc_options.end());
  storage.push_back("-options_left");
  storage.push_back("no");
  static std::vector<char*> argv;
  argv.clear();
  for (auto& s : storage) argv.push_back(s.data());
  argv.push_back(nullptr);
  int argc = static_cast<int>(storage.size());
  char** args = argv.data();
  if (PetscInitialize(&argc, &args, nullptr, nullptr) != 0)
    throw Error("PETSc could not be initialised");
  PetscPushErrorHandler(record_petsc_error, nullptr);
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank_);
  MPI_Comm_size(PETSC_COMM_WORLD, &size_);
}

Session::~Session() {
  PetscPopErrorHandler();
  PetscFinalize();
}

std::vector<std::string> Session::unused_options() const {
  PetscInt n = 0;
  char** names = nullptr;
  char** values = nullptr;
  std::vector<std::string> out;
  if (PetscOptionsLeftGet(nullptr, &n, &names, &values) != 0) return out;
  for (PetscInt i = 0; i < n; ++i) {
    const std::string name = names[i] ? names[i] : "";
    if (name == "options_left") continue;
    out.push_back("-" + name);
  }
  PetscOptionsLeftRestore(nullptr, &n, &names, &values);
  return out;
}

void collective(const std::function<void()>& step) {
  std::string message;
  bool failed = false;
  try {
    step();
  } catch (const std::bad_alloc&) {
    failed = true;
    message = "out of memory (its block of the model or a PETSc work array did not fit)";
  } catch (const std::exception& e) {
    failed = true;
    message = e.what();
  }
  int rank = 0, size = 1;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  int first = failed ? rank : size;
  MPI_Allreduce(MPI_IN_PLACE, &first, 1, MPI_INT, MPI_MIN, PETSC_COMM_WORLD);
  if (first == size) return;
  long long length = static_cast<long long>(message.size());
  MPI_Bcast(&length, 1, MPI_LONG_LONG, first, PETSC_COMM_WORLD);
  message.resize(static_cast<std::size_t>(length));
  MPI_Bcast(message.data(), static_cast<int>(length), MPI_CHAR, first, PETSC_COMM_WORLD);
  if (first != 0) message = "rank " + std::to_string(first) + ": " + message;
  throw Error(message);
}

bool broadcast_flag(bool value) {
  int flag = value ? 1 : 0;
  MPI_Bcast(&flag, 1, MPI_INT, 0, PETSC_COMM_WORLD);
  return flag != 0;
}

std::vector<double> gather_values_to_root(const std::vector<double>& mine,
                                          std::int64_t max_message) {
  return detail::gather_to_root(mine, MPI_DOUBLE, max_message);
}

}  // namespace mdp::distributed
