// Tyre-runway friction models (SPEC section 2, paper eq. 6-7).
//
// Table 1 of the paper is a table of Burckhardt coefficients, not Magic Formula
// ones; see docs/tyre-models.md. Three models are offered per runway segment:
//   burckhardt     mu = c1 (1 - exp(-c2 lambda)) - c3 lambda         (default)
//   pacejka        mu = D sin(C atan(B lambda - E (B lambda - atan(B lambda))))
//   paper_literal  mu = D sin(C atan(B lambda))   (Table 1 read as printed; C != 0)
#pragma once

#include <string>

namespace abs_plant {

enum class TyreKind { burckhardt, pacejka, paper_literal };

/// Location of the friction maximum over slip in [0, 1].
struct TyrePeak {
  double lambda_peak;
  double mu_peak;
};

struct TyreModel {
  TyreKind kind = TyreKind::burckhardt;
  // Burckhardt coefficients (default: dry asphalt, SPEC section 2).
  double c1 = 1.2801;
  double c2 = 23.99;
  double c3 = 0.52;
  // Magic Formula coefficients (pacejka and paper_literal; E unused by paper_literal).
  double B = 10.0;
  double C = 1.9;
  double D = 1.0;
  double E = 0.97;

  static TyreModel make_burckhardt(double c1, double c2, double c3);
  static TyreModel make_pacejka(double B, double C, double D, double E);
  /// Throws std::invalid_argument if C == 0 (the model would give zero friction).
  static TyreModel make_paper_literal(double D, double B, double C);

  /// Throws std::invalid_argument if the coefficients are unusable
  /// (non-finite, or paper_literal with C == 0).
  void validate() const;

  /// Friction coefficient. lambda is clamped to [-1, 1]; mu(-l) = -mu(l).
  double mu(double lambda) const;

  /// d mu / d lambda (analytic), same clamping and symmetry as mu().
  double dmu(double lambda) const;

  /// Maximum of mu over lambda in [0, 1]. Burckhardt: closed form (cheap);
  /// the other models: numeric_peak() (about 500 evaluations of mu: cache it).
  TyrePeak peak() const;

  /// Maximum of mu over [0, 1] for any model: 400-point grid, then golden section.
  TyrePeak numeric_peak() const;

  /// Largest |d mu / d lambda| over [0, 1] (grid), used for the sub-step rule.
  double max_slope() const;
};

const char* to_string(TyreKind kind);

/// Table 1 of the paper as Burckhardt coefficients (docs/tyre-models.md): the
/// one copy of the project (the FMU's runway choice, abs-sim --describe, and
/// through it the campaign generator and the comparison tools).
struct Table1Surface {
  const char* key;   // "dry", "wet", "icy": the runway classes of the scenarios
  const char* name;  // "dry asphalt", "wet asphalt", "ice"
  double c1, c2, c3;
};
inline constexpr Table1Surface kTable1[] = {
    {"dry", "dry asphalt", 1.2801, 23.99, 0.52},
    {"wet", "wet asphalt", 0.857, 33.822, 0.347},
    {"icy", "ice", 0.05, 306.39, 0.0},
};

}  // namespace abs_plant
