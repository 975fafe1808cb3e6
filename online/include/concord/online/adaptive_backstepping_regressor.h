#pragma once
// The known regressors φ_{i,q} of the parametric strict-feedback agent (3.1),
//
//   ẋ_{i,q} = x_{i,q+1} + φ_{i,q}(x̄_{i,q})ᵀ θ_i,   q = 1 … n−1,
//   ẋ_{i,n} = b_i u_i(ω_i) + φ_{i,n}(x_i)ᵀ θ_i + d_i(t),   y_i = x_{i,1},
//
// with θ_i ∈ R^p unknown, as the adaptive backstepping controller
// (adaptive_backstepping_controller.h) needs them: evaluable on doubles and on
// the nested forward-mode automatic-differentiation scalars (Eigen's
// AutoDiffScalar) that give the partial derivatives of the virtual controls.
//
// The derivative vectors have a fixed capacity (no heap allocation):
// BacksteppingVariableCapacity(n) variables for order n, nested n − 1 deep for
// the virtual control α_{i,1} (α_{i,n} needs ∂α_{i,n−1}, which needs the second
// derivatives of α_{i,n−2}, …). The largest order is the compile-time constant
// kBacksteppingMaxOrder.
//
// A regressor is written once as a generic functor and wrapped:
//
//   auto phi = MakeBacksteppingRegressor(/*order=*/2, /*parameters=*/1,
//       [](int q, const auto* x, auto* phi) {   // q = 1 … n; x = x_{i,1..n}
//         using std::sin;
//         using S = std::remove_cv_t<std::remove_pointer_t<decltype(x)>>;
//         phi[0] = q == 2 ? S(sin(x[0])) : backstepping::C<S>(0.0);
//       });
//
// φ_{i,q} may read x[0 … q−1] only (strict feedback); reading more is a
// modelling error that the controller cannot detect.

#include <Eigen/Core>
#include <memory>
#include <type_traits>
#include <unsupported/Eigen/AutoDiff>

namespace concord::online {

// Largest order n the controller supports (compile-time; checked at Setup()).
inline constexpr int kBacksteppingMaxOrder = 4;
// Largest number of parameters p_i of one agent.
inline constexpr int kBacksteppingMaxParameters = 8;
// Capacity of the derivative vectors for order n: the number of variables the
// virtual controls of agent i depend on, n + 1 + p_i + Σ_j (n + p_j) over its
// in-neighbours j, must not exceed it. Smaller for higher orders because a
// depth-d nested scalar holds (capacity + 1)^d numbers.
constexpr int BacksteppingVariableCapacity(int order) { return order <= 2 ? 48 : (order == 3 ? 24 : 12); }

namespace backstepping {

template <class S, int K>
using Ad = Eigen::AutoDiffScalar<Eigen::Matrix<S, Eigen::Dynamic, 1, 0, K, 1>>;

template <int Order, int Depth>
struct ScalarAt {
  using type = Ad<typename ScalarAt<Order, Depth - 1>::type, BacksteppingVariableCapacity(Order)>;
};
template <int Order>
struct ScalarAt<Order, 0> {
  using type = double;
};
// The scalar of order `Order` nested `Depth` deep (Depth 0 = double).
template <int Order, int Depth>
using Scalar = typename ScalarAt<Order, Depth>::type;

// A constant of scalar S: nested AutoDiffScalars do not mix with double
// directly, so a regressor writes C<S>(2.0) * x[0], not 2.0 * x[0].
template <class S>
S C(double v) {
  if constexpr (std::is_same_v<S, double>) {
    return v;
  } else {
    return S(C<typename S::Scalar>(v));
  }
}

}  // namespace backstepping

// The scalars a regressor is evaluated on: order n, nesting depth d.
namespace backstepping {
using ScalarN2D1 = Scalar<2, 1>;
using ScalarN3D1 = Scalar<3, 1>;
using ScalarN3D2 = Scalar<3, 2>;
using ScalarN4D1 = Scalar<4, 1>;
using ScalarN4D2 = Scalar<4, 2>;
using ScalarN4D3 = Scalar<4, 3>;
}  // namespace backstepping

#define CONCORD_BACKSTEPPING_SCALARS(X)          \
  X(double)                                      \
  X(::concord::online::backstepping::ScalarN2D1) \
  X(::concord::online::backstepping::ScalarN3D1) \
  X(::concord::online::backstepping::ScalarN3D2) \
  X(::concord::online::backstepping::ScalarN4D1) \
  X(::concord::online::backstepping::ScalarN4D2) \
  X(::concord::online::backstepping::ScalarN4D3)

class BacksteppingRegressor {
 public:
  BacksteppingRegressor(int order, int parameter_count) : order_(order), parameter_count_(parameter_count) {}
  virtual ~BacksteppingRegressor() = default;

  int order() const { return order_; }                      // n
  int parameter_count() const { return parameter_count_; }  // p_i = dim θ_i

  // phi ← φ_{i,q}(x̄_{i,q}) (p_i numbers) for q = 1 … n; x holds x_{i,1..n}.
#define CONCORD_BACKSTEPPING_DECLARE(S) virtual void Evaluate(int q, const S* x, S* phi) const = 0;
  CONCORD_BACKSTEPPING_SCALARS(CONCORD_BACKSTEPPING_DECLARE)
#undef CONCORD_BACKSTEPPING_DECLARE

 private:
  int order_;
  int parameter_count_;
};

template <class F>
class BacksteppingRegressorFromFunctor final : public BacksteppingRegressor {
 public:
  BacksteppingRegressorFromFunctor(int order, int parameter_count, F f)
      : BacksteppingRegressor(order, parameter_count), f_(std::move(f)) {}
#define CONCORD_BACKSTEPPING_DEFINE_ONE(S) \
  void Evaluate(int q, const S* x, S* phi) const override { f_(q, x, phi); }
  CONCORD_BACKSTEPPING_SCALARS(CONCORD_BACKSTEPPING_DEFINE_ONE)
#undef CONCORD_BACKSTEPPING_DEFINE_ONE

 private:
  F f_;
};

// Wraps a generic functor f(int q, const S* x, S* phi) (see the header comment).
template <class F>
std::shared_ptr<const BacksteppingRegressor> MakeBacksteppingRegressor(int order, int parameter_count, F f) {
  return std::make_shared<BacksteppingRegressorFromFunctor<F>>(order, parameter_count, std::move(f));
}

}  // namespace concord::online
