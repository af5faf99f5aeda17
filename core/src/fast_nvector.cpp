#include "fast_nvector.hpp"

#include <cmath>

namespace gaitid::core::detail {

namespace {

inline double* data(N_Vector v) { return NV_DATA_S(v); }
inline sunindextype len(N_Vector v) { return NV_LENGTH_S(v); }

void linear_sum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z) {
  const double* xd = data(x);
  const double* yd = data(y);
  double* zd = data(z);
  const sunindextype n = len(x);
  // The serial kernel's special cases, where they round differently from a x + b y.
  if (a == b && a != 1.0 && a != -1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
    return;
  }
  if (a == -b && a != 1.0 && a != -1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
    return;
  }
  for (sunindextype i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
}
void constant(realtype c, N_Vector z) {
  double* zd = data(z);
  const sunindextype n = len(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c;
}
void prod(N_Vector x, N_Vector y, N_Vector z) {
  const double* xd = data(x);
  const double* yd = data(y);
  double* zd = data(z);
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] * yd[i];
}
void div(N_Vector x, N_Vector y, N_Vector z) {
  const double* xd = data(x);
  const double* yd = data(y);
  double* zd = data(z);
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] / yd[i];
}
void scale(realtype c, N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c * xd[i];
}
void abs_(N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = std::fabs(xd[i]);
}
void inv(N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = 1.0 / xd[i];
}
void add_const(N_Vector x, realtype b, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + b;
}
realtype wsqrsum(N_Vector x, N_Vector w) {
  const double* xd = data(x);
  const double* wd = data(w);
  const sunindextype n = len(x);
  double sum = 0.0;
  for (sunindextype i = 0; i < n; ++i) {
    const double p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}
realtype wrms_norm(N_Vector x, N_Vector w) {
  return std::sqrt(wsqrsum(x, w) / static_cast<double>(len(x)));
}
realtype max_norm(N_Vector x) {
  const double* xd = data(x);
  const sunindextype n = len(x);
  double m = 0.0;
  for (sunindextype i = 0; i < n; ++i)
    if (std::fabs(xd[i]) > m) m = std::fabs(xd[i]);
  return m;
}
int linear_combination(int nv, realtype* c, N_Vector* X, N_Vector z) {
  double* zd = data(z);
  const sunindextype n = len(z);
  // The serial kernel's order: z = c0 x0 + c1 x1 + ... accumulated left to right.
  if (nv == 1) {
    scale(c[0], X[0], z);
    return 0;
  }
  if (nv == 2) {
    linear_sum(c[0], X[0], c[1], X[1], z);
    return 0;
  }
  // The serial kernel special-cases X[0] == z (z = c0 z + sum c_i x_i) and c0 == 1; computing
  // c0 x0 + ... in the same left-to-right order gives the same values in both.
  const double* x0 = data(X[0]);
  const double* x1 = data(X[1]);
  if (X[0] == z && c[0] == 1.0) {
    for (sunindextype j = 0; j < n; ++j) {
      double s = zd[j];
      for (int i = 1; i < nv; ++i) s += c[i] * data(X[i])[j];
      zd[j] = s;
    }
    return 0;
  }
  if (X[0] == z) {
    for (sunindextype j = 0; j < n; ++j) {
      double s = c[0] * zd[j];
      for (int i = 1; i < nv; ++i) s += c[i] * data(X[i])[j];
      zd[j] = s;
    }
    return 0;
  }
  for (sunindextype j = 0; j < n; ++j) {
    double s = c[0] * x0[j] + c[1] * x1[j];
    for (int i = 2; i < nv; ++i) s += c[i] * data(X[i])[j];
    zd[j] = s;
  }
  return 0;
}
int scale_add_multi(int nv, realtype* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  const double* xd = data(x);
  const sunindextype n = len(x);
  for (int i = 0; i < nv; ++i) {
    const double* yd = data(Y[i]);
    double* zd = data(Z[i]);
    for (sunindextype j = 0; j < n; ++j) zd[j] = a[i] * xd[j] + yd[j];
  }
  return 0;
}

}  // namespace

void use_fast_serial_ops(N_Vector v) {
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = &linear_sum;
  o->nvconst = &constant;
  o->nvprod = &prod;
  o->nvdiv = &div;
  o->nvscale = &scale;
  o->nvabs = &abs_;
  o->nvinv = &inv;
  o->nvaddconst = &add_const;
  o->nvwrmsnorm = &wrms_norm;
  o->nvwsqrsumlocal = &wsqrsum;
  o->nvmaxnorm = &max_norm;
  o->nvmaxnormlocal = &max_norm;
  if (o->nvlinearcombination) o->nvlinearcombination = &linear_combination;
  if (o->nvscaleaddmulti) o->nvscaleaddmulti = &scale_add_multi;
}

}  // namespace gaitid::core::detail
