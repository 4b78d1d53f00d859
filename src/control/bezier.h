// Bézier polynomials of the desired outputs y2^d(τ, α) of eq. (3): each output is a
// polynomial of order M (7 for the gait) in the phase s ∈ [0, 1] written in the
// Bernstein basis, b(s) = Σ_k α_k C(M,k) s^k (1−s)^(M−k). A Bezier holds one row of
// M+1 coefficients per output and evaluates all outputs with their first and second
// derivatives with respect to s; the chain rule to time (ẏd = b′ṡ, ÿd = b″ṡ² + b′s̈)
// is the caller's. Evaluation into caller-provided vectors does not allocate, nor does
// replacing the coefficients by ones of the same size (SetCoefficients), nor a fit with a
// BezierFitter once it is built.
#pragma once

#include <Eigen/Core>
#include <Eigen/QR>

namespace stonewalk {

// The phase τ(q) clamped to [0, 1], so desired outputs hold their end values when the
// swing foot is kept in the air past τ = 1 (docs/method.md §8).
double SaturatePhase(double phase);

struct BezierValue {
  Eigen::VectorXd value;   // b(s), one entry per output
  Eigen::VectorXd first;   // db/ds
  Eigen::VectorXd second;  // d²b/ds²
};

class Bezier {
 public:
  // coefficients: outputs × (M+1), column k holds α_k; M ≥ 1. Throws
  // std::invalid_argument on an empty or non-finite matrix.
  explicit Bezier(Eigen::MatrixXd coefficients);

  // Replaces the coefficients, with the constructor's checks (on a throw the old ones
  // stay); no heap allocation when the size is the current one.
  void SetCoefficients(const Eigen::Ref<const Eigen::MatrixXd>& coefficients);

  int order() const { return static_cast<int>(coefficients_.cols()) - 1; }
  int num_outputs() const { return static_cast<int>(coefficients_.rows()); }
  const Eigen::MatrixXd& coefficients() const { return coefficients_; }

  // Writes b(s), b′(s), b″(s) into vectors of size num_outputs(). s is used as given
  // (the polynomial extends outside [0, 1]); saturate it first where that matters.
  void Evaluate(double s, Eigen::Ref<Eigen::VectorXd> value, Eigen::Ref<Eigen::VectorXd> first,
                Eigen::Ref<Eigen::VectorXd> second) const;
  BezierValue Evaluate(double s) const;

 private:
  Eigen::MatrixXd coefficients_;
};

// The coefficients (one column per α_k, one row per output) of the part s ∈ [s0, 1] of
// a Bézier, reparametrised to [0, 1], in place: de Casteljau's subdivision, whose last
// entry of each round is a control point of the right part. No heap allocation.
template <typename Matrix>
void BezierTail(double s0, Matrix* coefficients) {
  const Eigen::Index order = coefficients->cols() - 1;
  for (Eigen::Index round = 1; round <= order; ++round) {
    for (Eigen::Index k = 0; k + round <= order; ++k) {
      coefficients->col(k) = (1.0 - s0) * coefficients->col(k) + s0 * coefficients->col(k + 1);
    }
  }
}

// Least-squares Bézier coefficients (rows × (order+1)) through samples: values column i
// at phase s(i). Needs at least order+1 distinct phases; throws std::invalid_argument
// otherwise. Samples of a Bézier of that order give its coefficients back exactly.
Eigen::MatrixXd FitBezier(const Eigen::VectorXd& s, const Eigen::MatrixXd& values, int order);

// FitBezier for repeated fits at the same phases: the basis is factored once, at
// construction, and Fit writes the coefficients into a caller-provided matrix without
// allocating. Gives FitBezier's result bit for bit (it performs the steps of Eigen's
// ColPivHouseholderQR::solve on buffers of the same types).
class BezierFitter {
 public:
  // Fits of `rows` outputs sampled at the phases s. Throws std::invalid_argument where
  // FitBezier would (fewer than order+1 distinct finite phases), or for rows < 0.
  BezierFitter(const Eigen::VectorXd& s, int order, int rows);

  int order() const { return static_cast<int>(qr_.cols()) - 1; }
  int num_samples() const { return static_cast<int>(qr_.rows()); }
  int num_outputs() const { return static_cast<int>(solution_.cols()); }

  // values: num_outputs() × num_samples(), column i at phase s(i). Writes the
  // num_outputs() × (order+1) coefficients into *coefficients (resized only when its
  // size differs). Throws std::invalid_argument for a wrong size or a non-finite value.
  void Fit(const Eigen::MatrixXd& values, Eigen::MatrixXd* coefficients);

 private:
  // FitBezier solves for values.transpose(), whose plain type is row-major.
  using Samples = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr_;  // of the Bernstein basis at s
  Samples rhs_;                                     // samples × outputs, then Qᵀ·values
  Samples solution_;                                // (order+1) × outputs
  Eigen::Matrix<double, 1, Eigen::Dynamic> householder_workspace_;  // outputs
};

}  // namespace stonewalk
