#pragma once
// Grasp postures from recorded sessions (`pbdvr grasp postures`): at each grasp event, the glove
// angles of that moment and the contacts of the hand with the grasped object, their normals
// turned into the hand frame by the hand tracker's orientation.

#include <string>
#include <string_view>
#include <vector>

#include "pbdvr/grasp/postures.h"

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::grasp {

struct SessionPostureOptions {
  int station = 1;                 // tracker station on the hand
  double contact_window_s = 0.05;  // contacts within this time of the grasp event count
  double max_glove_gap_s = 0.2;    // the glove sample used must be this close to the grasp
  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
};

// One posture per grasp event, in time order. subject = the session's meta "subject" (else the
// file name), trial = the event's data "trial" (else its ordinal), label = the event's data
// "label" or "grasp" (1..11 or a name; 0 when absent). The glove angles are those of the last
// glove sample at or before the grasp (22 sensors; 18-sensor gloves get the distal joints from
// the coupling DIP = 0.32 PIP^2 + 0.17 PIP of PROTOCOLS.md). contacts = distinct hand parts
// touching the grasped object within the window; one normal per part (the one nearest in time),
// n_hand = R_world_from_hand^T n_world with R_world_from_hand = R_world_from_transmitter *
// R_transmitter_from_receiver (the receiver's axes are aligned with the palm frame).
// Throws for a session without grasp events, without glove samples near a grasp, or with an
// unknown hand part.
std::vector<Posture> PosturesFromSession(const SessionPostureOptions& options,
                                         const std::string& session_path);

}  // namespace pbdvr::grasp
