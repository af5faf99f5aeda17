// gaitid_compare_id [DATA_DIR]: gaitid's planar inverse dynamics (and marker angles) on the public
// trials gatk_2d and opensim_subject01, against each lab's own result; prints RMSE and correlation
// per joint. DATA_DIR defaults to gaitid::io::data_dir(). Exit 1 with a message on a bad file.
#include <cstdio>
#include <exception>
#include <string>

#include "gaitid/io/data_dir.hpp"
#include "gaitid/lab/lab_compare.hpp"

int main(int argc, char** argv) {
  using namespace gaitid;
  if (argc > 2 || (argc == 2 && (std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help"))) {
    std::printf("usage: gaitid_compare_id [DATA_DIR]   (default %s)\n", io::data_dir().c_str());
    return argc > 2 ? 2 : 0;
  }
  const std::string dir = argc == 2 ? argv[1] : io::data_dir();
  try {
    const lab::Gatk2dResult g = lab::compare_gatk2d(dir + "/gatk_2d");
    std::printf("== gatk_2d: mass %.1f kg, thigh %.4f m, shank %.4f m, HAT %.4f m (markers), right foot: heel "
                "(%.4f, %.4f), metatarsal (%.4f, %.4f) m, radii %.4f / %.4f m\n",
                g.subject.mass, g.subject.thigh_length, g.subject.shank_length, g.subject.hat_length,
                g.subject.foot_r.heel.x(), g.subject.foot_r.heel.y(), g.subject.foot_r.metatarsal.x(),
                g.subject.foot_r.metatarsal.y(), g.subject.foot_r.heel_radius, g.subject.foot_r.metatarsal_radius);
    for (const auto& c : g.angles) std::printf("%s", lab::format_comparison(c).c_str());
    for (const auto& c : g.moments) std::printf("%s", lab::format_comparison(c).c_str());
    const lab::Subject01Result s = lab::compare_subject01(dir + "/opensim_subject01");
    std::printf("== subject01: mass %.1f kg (osim bodies %.2f kg), thigh %.4f m, shank %.4f m (osim joints), hip "
                "(%.4f, %.4f) m in the pelvis; right stance %.3f-%.3f s\n",
                s.subject.mass, s.osim_mass, s.subject.thigh_length, s.subject.shank_length,
                s.leg.hip_x, s.leg.hip_y, s.stance_start, s.stance_end);
    std::printf("%s", lab::format_comparison(s.moments).c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gaitid_compare_id: %s\n", e.what());
    return 1;
  }
  return 0;
}
