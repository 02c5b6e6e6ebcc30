// A tyre model's coefficients: construction and validation, without the
// friction curves (tyre.cpp). In the plant's configuration library
// (abs_plant_config), which the scenario loader uses without the model.
#include <cmath>
#include <stdexcept>

#include "abs_plant/tyre.hpp"

namespace abs_plant {

TyreModel TyreModel::make_burckhardt(double c1, double c2, double c3) {
  TyreModel m;
  m.kind = TyreKind::burckhardt;
  m.c1 = c1;
  m.c2 = c2;
  m.c3 = c3;
  m.validate();
  return m;
}

TyreModel TyreModel::make_pacejka(double B, double C, double D, double E) {
  TyreModel m;
  m.kind = TyreKind::pacejka;
  m.B = B;
  m.C = C;
  m.D = D;
  m.E = E;
  m.validate();
  return m;
}

TyreModel TyreModel::make_paper_literal(double D, double B, double C) {
  TyreModel m;
  m.kind = TyreKind::paper_literal;
  m.D = D;
  m.B = B;
  m.C = C;
  m.E = 0.0;
  m.validate();
  return m;
}

void TyreModel::validate() const {
  auto finite = [](double v) { return std::isfinite(v); };
  switch (kind) {
    case TyreKind::burckhardt:
      if (!finite(c1) || !finite(c2) || !finite(c3))
        throw std::invalid_argument("burckhardt tyre model: coefficients c1, c2, c3 must be finite");
      break;
    case TyreKind::pacejka:
      if (!finite(B) || !finite(C) || !finite(D) || !finite(E))
        throw std::invalid_argument("pacejka tyre model: coefficients B, C, D, E must be finite");
      break;
    case TyreKind::paper_literal:
      if (!finite(B) || !finite(C) || !finite(D))
        throw std::invalid_argument("paper_literal tyre model: coefficients D, B, C must be finite");
      if (C == 0.0)
        throw std::invalid_argument(
            "paper_literal tyre model with C = 0 gives zero friction at every slip (the paper's icy row "
            "read as a Magic Formula); use model = \"burckhardt\" for Table 1");
      break;
  }
}

const char* to_string(TyreKind kind) {
  switch (kind) {
    case TyreKind::burckhardt:
      return "burckhardt";
    case TyreKind::pacejka:
      return "pacejka";
    case TyreKind::paper_literal:
      return "paper_literal";
  }
  return "?";
}

}  // namespace abs_plant
