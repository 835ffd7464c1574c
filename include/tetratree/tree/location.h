// Where a point lies with respect to one closed cone (DESIGN §1), from the
// signs of its three cone coordinates. Index: the face opposite ray i is
// "face i"; ray i is ray i.
#pragma once
#include <array>
#include <string>

namespace tetratree {

enum class Location { inside, on_face, on_ray, apex, outside };

struct ConeLocation {
  Location where = Location::outside;
  int index = -1;  // face (on_face) or ray (on_ray) index, else -1
};

// From the signs (-1, 0, +1) of (α, β, γ).
inline ConeLocation location_from_signs(const std::array<int, 3>& s) {
  int zeros = 0, neg = 0;
  for (int x : s) {
    zeros += (x == 0);
    neg += (x < 0);
  }
  if (neg > 0) return {Location::outside, -1};
  if (zeros == 0) return {Location::inside, -1};
  if (zeros == 3) return {Location::apex, -1};
  if (zeros == 1) {
    for (int i = 0; i < 3; ++i)
      if (s[i] == 0) return {Location::on_face, i};
  }
  for (int i = 0; i < 3; ++i)  // two zeros: on the ray whose coordinate is not zero
    if (s[i] != 0) return {Location::on_ray, i};
  return {Location::outside, -1};
}

inline std::string to_string(const ConeLocation& l) {
  switch (l.where) {
    case Location::inside: return "inside";
    case Location::on_face: return "face" + std::to_string(l.index);
    case Location::on_ray: return "ray" + std::to_string(l.index);
    case Location::apex: return "apex";
    case Location::outside: return "outside";
  }
  return "?";
}

}  // namespace tetratree
