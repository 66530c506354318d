#include <kolsky/fem/face_trace.h>

#include <algorithm>
#include <stdexcept>

namespace kolsky::fem
{
  FaceTrace::FaceTrace(double x, std::vector<Node> nodes, std::vector<std::vector<unsigned>> edges, double area)
    : x_(x), nodes_(std::move(nodes)), edges_(std::move(edges)), area_(area)
  {
    if (nodes_.empty() || edges_.empty())
      throw std::logic_error("a bar face without nodes or edges");
  }

  std::vector<std::pair<unsigned, double>> FaceTrace::shape_values(double lateral) const
  {
    const std::vector<unsigned> *edge = &edges_.front();
    for (const auto &e : edges_)
      if (lateral >= nodes_[e.front()].lateral)
        edge = &e;
    const double s = std::clamp(lateral, nodes_[edges_.front().front()].lateral, nodes_[edges_.back().back()].lateral);
    std::vector<std::pair<unsigned, double>> values;
    for (const unsigned j : *edge)
      {
        double phi = 1.0;
        for (const unsigned l : *edge)
          if (l != j)
            phi *= (s - nodes_[l].lateral) / (nodes_[j].lateral - nodes_[l].lateral);
        values.emplace_back(j, phi);
      }
    return values;
  }

  double FaceTrace::mean(const dealii::Vector<double> &dofs) const
  {
    double s = 0.0;
    for (const Node &n : nodes_)
      s += n.area * dofs[n.axial_dof];
    return s / area_;
  }
} // namespace kolsky::fem
