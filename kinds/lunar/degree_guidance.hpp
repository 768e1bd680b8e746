#pragma once
// Which gravity degree an altitude needs: the converged degrees of docs/models.md ("Which
// degree an altitude needs"), measured by bench/degree/degree_table.sh on LP165P (six circular
// orbits per altitude, three inclinations x two nodes, 120 days, each against its degree-165
// flight): the lowest of 20, 50 and 100 from which every higher degree changes the orbit's
// uncontrolled lifetime (law "none") or maintained time (a maintenance law) by at most 5 %.
// Below 20 km nothing was measured: the 20 km row applies, and the warning says so. A campaign
// that means its lower degree ([gravity] degree_check = "accept": a quick test, a degree study)
// is not warned.
#include <cmath>
#include <string>

namespace perilune::lunar {

struct DegreeGuidance {
  double altitude_km;    // the table's row
  int uncontrolled;      // converged degree for the uncontrolled lifetime
  int maintained;        // converged degree for the maintained time (20 mN, law liu2022)
};

inline constexpr DegreeGuidance kDegreeGuidance[] = {
    {20.0, 100, 100},
    {30.0, 100, 100},
    {50.0, 50, 20},
    {100.0, 50, 20},
};

// The row nearest the lowest altitude a campaign starts from (the 20 km row below 20 km).
inline const DegreeGuidance& degree_guidance_for(double altitude_km) {
  const DegreeGuidance* row = &kDegreeGuidance[0];
  for (const DegreeGuidance& g : kDegreeGuidance)
    if (std::abs(g.altitude_km - altitude_km) < std::abs(row->altitude_km - altitude_km)) row = &g;
  return *row;
}

}  // namespace perilune::lunar
