// SPDX-License-Identifier: GPL-2.0-or-later
// The context, vectors and C callbacks both SUNDIALS adapters use (sundials_support.hpp).
#include "sundials_support.hpp"

#include <stdexcept>

#if SIFT_CVODE_WORKAROUNDS
#include "vector_ops.hpp"
#endif

namespace sift::sim::detail {

void Callbacks::rethrow_pending() {
  if (!error) return;
  std::exception_ptr e = error;
  error = nullptr;
  std::rethrow_exception(e);
}

int Callbacks::rhs_cb(sunrealtype t, N_Vector y, N_Vector ydot, void* data) {
  auto* self = static_cast<Callbacks*>(data);
  try {
    self->sys.rhs(t, self->view(y), self->view(ydot));
    return 0;
  } catch (...) {
    self->error = std::current_exception();
    return -1;
  }
}

int Callbacks::root_cb(sunrealtype t, N_Vector y, sunrealtype* g, void* data) {
  auto* self = static_cast<Callbacks*>(data);
  try {
    self->sys.roots(t, self->view(y), {g, self->roots});
    return 0;
  } catch (...) {
    self->error = std::current_exception();
    return -1;
  }
}

#if SUNDIALS_VERSION_MAJOR >= 7
void Callbacks::err_cb(int /*line*/, const char* func, const char* /*file*/, const char* msg,
                       SUNErrCode /*code*/, void* data, SUNContext /*ctx*/) {
  auto* self = static_cast<Callbacks*>(data);
  self->message = std::string(func != nullptr ? func : "") + ": " + (msg != nullptr ? msg : "");
}
#else
void Callbacks::err_cb(int /*code*/, const char* module, const char* function, char* msg,
                       void* data) {
  auto* self = static_cast<Callbacks*>(data);
  self->message = std::string(module != nullptr ? module : "") +
                  "::" + (function != nullptr ? function : "") + ": " + (msg != nullptr ? msg : "");
}
#endif

ContextPtr make_context([[maybe_unused]] Callbacks& cb) {
  SUNContext ctx = nullptr;
#if SUNDIALS_VERSION_MAJOR >= 7
  if (SUNContext_Create(SUN_COMM_NULL, &ctx) != 0)
    throw std::runtime_error("sim: SUNContext_Create failed");
  ContextPtr p(ctx);
  SUNContext_ClearErrHandlers(ctx);
  SUNContext_PushErrHandler(ctx, &Callbacks::err_cb, &cb);
  return p;
#else
  if (SUNContext_Create(nullptr, &ctx) != 0)
    throw std::runtime_error("sim: SUNContext_Create failed");
  return ContextPtr(ctx);
#endif
}

VectorPtr make_vector(SUNContext ctx, std::size_t n, [[maybe_unused]] bool fast) {
  VectorPtr v(N_VNew_Serial(static_cast<sunindextype>(n), ctx));
  if (!v) throw std::runtime_error("sim: N_VNew_Serial failed");
#if SIFT_CVODE_WORKAROUNDS
  if (fast) use_fast_vector_ops(v.get());  // before an integrator clones it
#endif
  N_VConst(0.0, v.get());
  return v;
}

}  // namespace sift::sim::detail
