#pragma once
/// @file
/// Internal to lib/mdp/distributed: PETSc error codes as `mdp::Error`, and owning handles.

#include <petscksp.h>

#include <string>

namespace mdp::distributed::detail {

/// Throws `mdp::Error` with PETSc's message when `code` is not 0.
void check(PetscErrorCode code, const char* call);

/// An owned PETSc object (Vec, Mat, KSP): destroyed with the object.
template <class T, PetscErrorCode (*Destroy)(T*)>
struct Handle {
  T h = nullptr;  ///< the PETSc object, or null
  Handle() = default;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }
  /// Destroys the object, if any.
  void reset() {
    if (h) Destroy(&h);
    h = nullptr;
  }
  /// The object, for PETSc calls.
  operator T() const { return h; }
  /// Destroys the current object and returns where PETSc writes a new one.
  T* out() {
    reset();
    return &h;
  }
};

/// An owned Vec.
using OwnedVec = Handle<Vec, VecDestroy>;
/// An owned Mat.
using OwnedMat = Handle<Mat, MatDestroy>;
/// An owned KSP.
using OwnedKsp = Handle<KSP, KSPDestroy>;

}  // namespace mdp::distributed::detail

/// Calls PETSc and throws `mdp::Error` on failure.
#define MDP_PETSC(call) ::mdp::distributed::detail::check((call), #call)
