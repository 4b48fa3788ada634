#include "mpbench/experiment/paper_reference.hpp"

namespace mpb {

const PaperReference& paper_reference() {
  // clang-format off
  static const PaperReference reference{
      "Y. S. Shao, Y. Wu, L. Jarin-Lipschitz, P. Chaudhari, V. Kumar, \"Design and Evaluation of "
      "Motion Planners for Quadrotors in Environments with Varying Complexities\", Tables I and II",
      600,
      {
          // map        front-end     front-end GCOPTER ALTRO
          {"real",     "jps",        1.000,    0.800,  0.916},
          {"real",     "rrtstar",    0.985,    0.916,  0.956},
          {"real",     "mpl",        0.874,    0.852,  0.864},
          {"real",     "sst",        0.738,    0.707,  0.617},
          {"real",     "dispersion", 0.754,    0.713,  0.683},
          {"maze",     "jps",        1.000,    0.871,  0.752},
          {"maze",     "rrtstar",    0.998,    0.991,  0.812},
          {"maze",     "mpl",        0.187,    0.187,  0.187},
          {"maze",     "sst",        0.338,    0.318,  0.169},
          {"maze",     "dispersion", 0.860,    0.752,  0.504},
          {"obstacle", "jps",        1.000,    0.698,  0.895},
          {"obstacle", "rrtstar",    0.998,    0.898,  0.960},
          {"obstacle", "mpl",        0.828,    0.790,  0.748},
          {"obstacle", "sst",        0.731,    0.688,  0.472},
          {"obstacle", "dispersion", 0.765,    0.715,  0.551},
      },
      {
          // front-end  fe ms   GCOPTER: total ms, traj s, jerk, track cm, rpm3   ALTRO: the same
          {"jps",        77,  {815, 8.60, 4.55, 2.1, 7.79}, {115, 10.31, 2.99, 1.3, 11.13}},
          {"rrtstar",   109,  {479, 8.45, 4.47, 2.1, 5.40}, {135,  8.37, 3.35, 1.7,  5.84}},
          {"mpl",       184,  {328, 8.10, 4.23, 3.6, 6.84}, {216,  9.15, 3.93, 1.8,  8.87}},
          {"sst",       204,  {538, 8.91, 4.72, 2.0, 8.93}, {269, 14.45, 5.63, 2.3, 31.14}},
          {"dispersion",185,  {586, 9.07, 4.72, 2.0, 7.73}, {244, 11.60, 6.38, 2.7, 18.42}},
      }};
  // clang-format on
  return reference;
}

}  // namespace mpb
