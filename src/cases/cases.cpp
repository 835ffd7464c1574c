#include "tetratree/cases/cases.h"

namespace tetratree {

Case generic_case(const CaseCounts& k) {
  if (k.n_rays == 3) return Case::three_rays;
  switch (k.n_in * 100 + k.n_rays * 10 + k.n_faces) {
    case 2: return Case::c7;
    case 3: return Case::c5;
    case 12: return Case::c1;
    case 13: return Case::c6;
    case 22: return Case::c2;
    case 101: return Case::c3;
    case 102: return Case::c11;
    case 112: return Case::c8;
    case 122: return Case::c9;
    case 201: return Case::c4;
    case 212: return Case::c10;
    default: return Case::unlisted;
  }
}

bool is_rejected(Case c) { return c == Case::rejected_touch || c == Case::rejected_coplanar; }
bool is_special(Case c) { return static_cast<int>(c) >= 12; }

bool is_case_code(int code) { return (code >= 0 && code <= 17) || code == 20 || code == 21; }

const char* case_name(Case c) {
  switch (c) {
    case Case::whole: return "whole";
    case Case::c1: return "1";
    case Case::c2: return "2";
    case Case::c3: return "3";
    case Case::c4: return "4";
    case Case::c5: return "5";
    case Case::c6: return "6";
    case Case::c7: return "7";
    case Case::c8: return "8";
    case Case::c9: return "9";
    case Case::c10: return "10";
    case Case::c11: return "11";
    case Case::vertex_on_boundary: return "vertex_on_boundary";
    case Case::edge_on_ray: return "edge_on_ray";
    case Case::through_apex: return "through_apex";
    case Case::coplanar: return "coplanar";
    case Case::three_rays: return "three_rays";
    case Case::unlisted: return "unlisted";
    case Case::rejected_touch: return "rejected_touch";
    case Case::rejected_coplanar: return "rejected_coplanar";
  }
  return "?";
}

}  // namespace tetratree
