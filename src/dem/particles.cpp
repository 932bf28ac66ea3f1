#include "dem/particles.hpp"

#include <numbers>

namespace dem {

double sphere_mass(double radius_m, double density_kg_m3) {
  return density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * radius_m * radius_m * radius_m;
}

void Particles::add(std::int64_t user_id, const Vec3& position, double radius, double density_kg_m3,
                    std::uint16_t material_index, const Vec3& velocity) {
  id.push_back(user_id);
  tag.push_back(static_cast<std::uint32_t>(tag.size()));
  position_m.push_back(position);
  velocity_m_s.push_back(velocity);
  spin_rad_s.push_back({});
  force_N.push_back({});
  torque_N_m.push_back({});
  radius_m.push_back(0.0);
  mass_kg.push_back(0.0);
  inv_mass_per_kg.push_back(0.0);
  inv_inertia_per_kg_m2.push_back(0.0);
  material.push_back(material_index);
  set_radius(size() - 1, radius, density_kg_m3);
}

void Particles::set_radius(std::size_t i, double radius, double density_kg_m3) {
  const double m = sphere_mass(radius, density_kg_m3);
  radius_m[i] = radius;
  mass_kg[i] = m;
  inv_mass_per_kg[i] = 1.0 / m;
  inv_inertia_per_kg_m2[i] = 1.0 / (0.4 * m * radius * radius);
}

namespace {
template <class T>
void apply_order(std::vector<T>& v, const std::vector<std::uint32_t>& order, std::vector<T>& tmp) {
  tmp.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) tmp[k] = v[order[k]];
  v.swap(tmp);
}
}  // namespace

void Particles::permute(const std::vector<std::uint32_t>& order) {
  std::vector<Vec3> tv;
  std::vector<double> td;
  apply_order(position_m, order, tv);
  apply_order(velocity_m_s, order, tv);
  apply_order(spin_rad_s, order, tv);
  apply_order(force_N, order, tv);
  apply_order(torque_N_m, order, tv);
  apply_order(radius_m, order, td);
  apply_order(mass_kg, order, td);
  apply_order(inv_mass_per_kg, order, td);
  apply_order(inv_inertia_per_kg_m2, order, td);
  std::vector<std::int64_t> ti;
  apply_order(id, order, ti);
  std::vector<std::uint32_t> tt;
  apply_order(tag, order, tt);
  std::vector<std::uint16_t> tm;
  apply_order(material, order, tm);
}

// While the force pass keeps the balls' state in its records, a step reads only the masses and
// inverse inertias here (the leapfrog step); the rest is brought up to date when read.
void Particles::add_memory_items(std::vector<MemoryItem>& items) const {
  add_memory_item(items, "particles: id", id, false);
  add_memory_item(items, "particles: tag", tag, false);
  add_memory_item(items, "particles: position", position_m, false);
  add_memory_item(items, "particles: velocity", velocity_m_s, false);
  add_memory_item(items, "particles: spin", spin_rad_s, false);
  add_memory_item(items, "particles: force", force_N, false);
  add_memory_item(items, "particles: torque", torque_N_m, false);
  add_memory_item(items, "particles: radius", radius_m, false);
  add_memory_item(items, "particles: mass", mass_kg, true);
  add_memory_item(items, "particles: 1/mass", inv_mass_per_kg, false);
  add_memory_item(items, "particles: 1/inertia", inv_inertia_per_kg_m2, true);
  add_memory_item(items, "particles: material", material, false);
}

}  // namespace dem
