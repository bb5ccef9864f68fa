#include "upscale/darcy_fem.hpp"

#include <cmath>
#include <numeric>
#include <stdexcept>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <fmt/format.h>

#include "core/error.hpp"

namespace shearperm::upscale {
namespace {

using ElementMatrix = Eigen::Matrix<double, 8, 8>;
using SparseMatrix = Eigen::SparseMatrix<double>;

/// The structured grid: elements per axis, element edges, nodes x fastest.
struct Mesh {
  std::array<int, 3> elements{};
  std::array<int, 3> refine{};
  Eigen::Vector3d h;  // element edges, m
  int axis = 0;

  std::size_t node_count() const { return static_cast<std::size_t>(elements[0] + 1) * (elements[1] + 1) * (elements[2] + 1); }
  std::size_t element_count() const { return static_cast<std::size_t>(elements[0]) * elements[1] * elements[2]; }
  std::size_t node(int i, int j, int k) const { return static_cast<std::size_t>(i) + (elements[0] + 1) * (static_cast<std::size_t>(j) + (elements[1] + 1) * k); }
  /// The 8 nodes of element (i, j, k), local node a = a0 + 2 a1 + 4 a2 (a_d the corner along axis d).
  std::array<std::size_t, 8> element_nodes(int i, int j, int k) const {
    std::array<std::size_t, 8> n{};
    for (int a = 0; a < 8; ++a) n[a] = node(i + (a & 1), j + ((a >> 1) & 1), k + ((a >> 2) & 1));
    return n;
  }
  /// Where node n lies along the flow axis: -1 on the inlet face, +1 on the outlet face, else 0.
  int face(std::size_t n) const {
    std::array<std::size_t, 3> ijk{n % (elements[0] + 1), (n / (elements[0] + 1)) % (elements[1] + 1), n / (static_cast<std::size_t>(elements[0] + 1) * (elements[1] + 1))};
    if (ijk[axis] == 0) return -1;
    if (ijk[axis] == static_cast<std::size_t>(elements[axis])) return 1;
    return 0;
  }
};

/// Visits every element with its cell index and its nodes, x fastest.
template <class Visit>
void for_each_element(const Mesh& mesh, const CellField& field, Visit&& visit) {
  for (int k = 0; k < mesh.elements[2]; ++k)
    for (int j = 0; j < mesh.elements[1]; ++j)
      for (int i = 0; i < mesh.elements[0]; ++i)
        visit(field.index(i / mesh.refine[0], j / mesh.refine[1], k / mesh.refine[2]), mesh.element_nodes(i, j, k));
}

Mesh make_mesh(const CellField& field, int axis, const std::array<int, 3>& refine) {
  Mesh m;
  m.axis = axis, m.refine = refine;
  for (int d = 0; d < 3; ++d) {
    m.elements[d] = field.cells[d] * refine[d];
    m.h[d] = field.cell_size[d] / refine[d];
  }
  return m;
}

/// The Q1 stiffness ∫ ∇N_a · K ∇N_b dV of a box element of edges h: 2 x 2 x 2 Gauss points, exact
/// for this integrand (degree 2 in each local coordinate).
ElementMatrix element_matrix(const Eigen::Matrix3d& k, const Eigen::Vector3d& h) {
  const double g[2] = {0.5 - 0.5 / std::sqrt(3.0), 0.5 + 0.5 / std::sqrt(3.0)};
  const double volume = h.prod();
  ElementMatrix ke = ElementMatrix::Zero();
  for (int q = 0; q < 8; ++q) {
    const Eigen::Vector3d xi(g[q & 1], g[(q >> 1) & 1], g[(q >> 2) & 1]);
    Eigen::Matrix<double, 3, 8> grad;  // ∂N_a/∂x_d at the Gauss point
    for (int a = 0; a < 8; ++a) {
      const int c[3] = {a & 1, (a >> 1) & 1, (a >> 2) & 1};
      double phi[3], dphi[3];
      for (int d = 0; d < 3; ++d) phi[d] = c[d] ? xi[d] : 1.0 - xi[d], dphi[d] = (c[d] ? 1.0 : -1.0) / h[d];
      grad(0, a) = dphi[0] * phi[1] * phi[2];
      grad(1, a) = phi[0] * dphi[1] * phi[2];
      grad(2, a) = phi[0] * phi[1] * dphi[2];
    }
    ke += grad.transpose() * k * grad * (volume / 8.0);
  }
  return ke;
}

/// One element matrix per cell, for the tensors divided by `scale` (keeps the system near unity).
std::vector<ElementMatrix> cell_matrices(const CellField& field, const Mesh& mesh, double scale) {
  std::vector<ElementMatrix> out;
  out.reserve(field.k.size());
  for (const Eigen::Matrix3d& k : field.k) out.push_back(element_matrix(k / scale, mesh.h));
  return out;
}

/// Union-find root with path halving.
std::size_t root(std::vector<std::size_t>& parent, std::size_t n) {
  while (parent[n] != n) n = parent[n] = parent[parent[n]];
  return n;
}

/// The nodes flow can reach: those of open elements whose connected set (through open elements)
/// touches the inlet or the outlet. A set that touches neither has no defined pressure and is
/// removed; `open_path` says whether some set touches both.
struct Reach {
  std::vector<char> active;
  bool open_path = false;
  std::size_t removed = 0;
};

Reach reachable_nodes(const Mesh& mesh, const CellField& field) {
  const std::size_t n = mesh.node_count();
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  std::vector<char> in_open(n, 0);
  for_each_element(mesh, field, [&](std::size_t cell, const std::array<std::size_t, 8>& nodes) {
    if (is_closed(field.k[cell])) return;
    for (std::size_t a : nodes) in_open[a] = 1;
    for (int a = 1; a < 8; ++a) {
      const std::size_t r0 = root(parent, nodes[0]), ra = root(parent, nodes[a]);
      if (r0 != ra) parent[ra] = r0;
    }
  });
  std::vector<char> touches_inlet(n, 0), touches_outlet(n, 0);
  for (std::size_t a = 0; a < n; ++a) {
    if (!in_open[a]) continue;
    const int f = mesh.face(a);
    if (f < 0) touches_inlet[root(parent, a)] = 1;
    if (f > 0) touches_outlet[root(parent, a)] = 1;
  }
  Reach r;
  r.active.assign(n, 0);
  for (std::size_t a = 0; a < n; ++a) {
    if (!in_open[a]) continue;
    const std::size_t top = root(parent, a);
    r.active[a] = touches_inlet[top] || touches_outlet[top];
    r.removed += !r.active[a];
    r.open_path = r.open_path || (touches_inlet[top] && touches_outlet[top]);
  }
  return r;
}

/// Unknown number of each node: reachable and not on the inlet or outlet face; -1 otherwise.
std::vector<long> number_unknowns(const Mesh& mesh, const Reach& reach, std::size_t& count) {
  std::vector<long> id(mesh.node_count(), -1);
  count = 0;
  for (std::size_t a = 0; a < id.size(); ++a)
    if (reach.active[a] && mesh.face(a) == 0) id[a] = static_cast<long>(count++);
  return id;
}

/// The prescribed pressures: 1 on the inlet face, 0 on the outlet face (others unused).
std::vector<double> boundary_pressure(const Mesh& mesh) {
  std::vector<double> p(mesh.node_count(), 0.0);
  for (std::size_t a = 0; a < p.size(); ++a) p[a] = mesh.face(a) < 0 ? 1.0 : 0.0;
  return p;
}

struct LinearSystem {
  SparseMatrix a;
  Eigen::VectorXd b;
};

/// A_ff p_f = -A_fd p_d over the reachable elements (at most 27 entries per column).
LinearSystem assemble(const Mesh& mesh, const CellField& field, const std::vector<ElementMatrix>& ke, const Reach& reach,
                      const std::vector<long>& id, std::size_t unknowns, const std::vector<double>& p_boundary) {
  LinearSystem s;
  s.a.resize(static_cast<long>(unknowns), static_cast<long>(unknowns));
  s.b = Eigen::VectorXd::Zero(static_cast<long>(unknowns));
  // every node on the two pressure faces (one element layer): nothing to solve. Eigen 3.4's
  // makeCompressed() reads outer index 1 of a 0 x 0 matrix (AddressSanitizer, make test-sanitize)
  if (unknowns == 0) return s;
  s.a.reserve(Eigen::VectorXi::Constant(static_cast<long>(unknowns), 27));
  for_each_element(mesh, field, [&](std::size_t cell, const std::array<std::size_t, 8>& nodes) {
    if (is_closed(field.k[cell]) || !reach.active[nodes[0]]) return;
    for (int a = 0; a < 8; ++a) {
      if (id[nodes[a]] < 0) continue;
      for (int c = 0; c < 8; ++c) {
        if (id[nodes[c]] >= 0)
          s.a.coeffRef(id[nodes[a]], id[nodes[c]]) += ke[cell](a, c);
        else
          s.b[id[nodes[a]]] -= ke[cell](a, c) * p_boundary[nodes[c]];
      }
    }
  });
  s.a.makeCompressed();
  return s;
}

struct Solution {
  Eigen::VectorXd p;
  std::string solver = "none";
  long iterations = 0;
  double residual = 0;
};

Solution solve(const LinearSystem& s, const DarcyOptions& options) {
  Solution out;
  if (s.b.size() == 0) return out;
  const double b_norm = s.b.norm();
  if (b_norm == 0) {
    out.p = Eigen::VectorXd::Zero(s.b.size());
    return out;
  }
  if (static_cast<std::size_t>(s.b.size()) < options.direct_below) {
    Eigen::SimplicialLDLT<SparseMatrix> ldlt(s.a);
    if (ldlt.info() != Eigen::Success) throw RuntimeError("upscale: the sparse Cholesky factorization failed (the Darcy matrix is not positive definite)");
    out.p = ldlt.solve(s.b);
    out.solver = "direct";
  } else {
    Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper, Eigen::IncompleteCholesky<double>> cg;
    cg.setTolerance(options.tolerance);
    cg.setMaxIterations(std::max<long>(1000, 4 * s.b.size()));
    cg.compute(s.a);
    if (cg.info() != Eigen::Success) throw RuntimeError("upscale: the incomplete Cholesky preconditioner failed");
    out.p = cg.solve(s.b);
    out.solver = "cg-ichol";
    out.iterations = cg.iterations();
  }
  out.residual = (s.b - s.a * out.p).norm() / b_norm;
  if (!(out.residual <= options.tolerance))
    throw RuntimeError(fmt::format("upscale: the {} solve stopped at relative residual {:.3e} above {:.1e}", out.solver, out.residual, options.tolerance));
  return out;
}

/// Nodal reactions Σ_e K_e p_e summed on the inlet and the outlet faces: the flux each face passes.
std::pair<double, double> face_fluxes(const Mesh& mesh, const CellField& field, const std::vector<ElementMatrix>& ke, const Reach& reach,
                                      const std::vector<double>& p) {
  double inflow = 0, outflow = 0;
  for_each_element(mesh, field, [&](std::size_t cell, const std::array<std::size_t, 8>& nodes) {
    if (is_closed(field.k[cell]) || !reach.active[nodes[0]]) return;
    Eigen::Matrix<double, 8, 1> pe;
    for (int a = 0; a < 8; ++a) pe[a] = p[nodes[a]];
    const Eigen::Matrix<double, 8, 1> r = ke[cell] * pe;
    for (int a = 0; a < 8; ++a) {
      const int f = mesh.face(nodes[a]);
      if (f < 0) inflow += r[a];
      if (f > 0) outflow -= r[a];
    }
  });
  return {inflow, outflow};
}

double largest_component(const CellField& field) {
  double m = 0;
  for (const Eigen::Matrix3d& k : field.k) m = std::max(m, k.cwiseAbs().maxCoeff());
  return m;
}

}  // namespace

DarcyResult solve_darcy(const CellField& field, int axis, const DarcyOptions& options) {
  if (axis < 0 || axis > 2) throw std::invalid_argument("solve_darcy: axis must be 0, 1 or 2");
  for (int r : options.refine)
    if (r < 1) throw std::invalid_argument("solve_darcy: refinement must be at least 1 element per cell edge");
  const Mesh mesh = make_mesh(field, axis, options.refine);
  DarcyResult out;
  out.elements = mesh.element_count(), out.nodes = mesh.node_count();
  out.averages = cell_averages(field, axis);
  for (const Eigen::Matrix3d& k : field.k) out.closed_cells += is_closed(k);
  const Reach reach = reachable_nodes(mesh, field);
  out.open_path = reach.open_path, out.removed_nodes = reach.removed;
  if (!reach.open_path) {
    out.solver = "none";
    return out;
  }
  // phases: element matrices, unknowns, assembly, solve, face fluxes, k_eff
  const double scale = largest_component(field);
  const std::vector<ElementMatrix> ke = cell_matrices(field, mesh, scale);
  std::size_t unknowns = 0;
  const std::vector<long> id = number_unknowns(mesh, reach, unknowns);
  std::vector<double> p = boundary_pressure(mesh);
  const LinearSystem system = assemble(mesh, field, ke, reach, id, unknowns, p);
  const Solution solution = solve(system, options);
  for (std::size_t a = 0; a < p.size(); ++a)
    if (id[a] >= 0) p[a] = solution.p[id[a]];
  out.unknowns = unknowns, out.solver = solution.solver, out.iterations = solution.iterations, out.residual = solution.residual;
  const auto [inflow, outflow] = face_fluxes(mesh, field, ke, reach, p);
  out.inflow = inflow * scale, out.outflow = outflow * scale;
  out.flux_mismatch = inflow != 0 ? std::abs(inflow - outflow) / std::abs(inflow) : 0.0;
  const double length = field.cells[axis] * field.cell_size[axis];
  const double area = field.cells[(axis + 1) % 3] * field.cell_size[(axis + 1) % 3] * field.cells[(axis + 2) % 3] * field.cell_size[(axis + 2) % 3];
  out.k_eff = out.inflow * length / area;  // Q L / (A Δp), Δp = 1 Pa, viscosity 1 Pa s
  // the iterative solve leaves a relative flux error of order its tolerance times the condition
  // number: 1e-6 is far above it and far below any real violation
  const double slack = 1e-6 * out.averages.upper_bound;
  if (out.k_eff > out.averages.upper_bound + slack || out.k_eff < out.averages.lower_bound - slack)
    throw RuntimeError(fmt::format("upscale: k_fem = {:.6e} m² outside the Wiener bounds [{:.6e}, {:.6e}] (a solver defect)", out.k_eff,
                                   out.averages.lower_bound, out.averages.upper_bound));
  return out;
}

}  // namespace shearperm::upscale
