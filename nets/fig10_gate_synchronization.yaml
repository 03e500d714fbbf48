# Fig. 10: distributed implementation of the synchronization of two machines (paper section 3). The
# shared transition "hand the turned part from the lathe to the mill" needs both machines; each
# machine's controller gets its own transitions, and they synchronize only through internal gate
# signals (`place:P`, carried by asynchronous messages between the controllers), never through arcs:
#   1. the lathe has finished a part and offers it (`lathe_offering`);
#   2. the mill sees the offer (permissive place:lathe_offering) and clamps the part (`mill_clamping`);
#   3. the lathe sees the mill has clamped (permissive place:mill_clamping and done:mill_clamping) and
#      opens its chuck;
#   4. the mill sees the lathe has let go (inhibitive place:lathe_offering and place:lathe_unchucking):
#      the part is its own now and it starts milling;
#   5. the lathe waits until the mill has left the hand-over (inhibitive place:mill_clamping) before it
#      loads the next raw part.
# So the part is always held by at least one machine. Gate `lathe.raw_part` says a raw part is loaded.
net: fig10_gate_synchronization
places:
  - {id: lathe_idle, tokens: 1, label: Lathe idle, controller: lathe}
  - id: lathe_turning
    label: Turning
    controller: lathe
    action: {device: lathe, command: TURN, params: {program: O2001}}
  - {id: lathe_offering, label: "Part finished, offered to the mill", controller: lathe}
  - id: lathe_unchucking
    label: Open the chuck
    controller: lathe
    action: {device: lathe, command: UNCHUCK}
  - {id: lathe_handed_over, label: Part handed over, controller: lathe}
  - {id: mill_idle, tokens: 1, label: Mill idle, controller: mill}
  - id: mill_clamping
    label: Clamp the offered part
    controller: mill
    action: {device: mill, command: CLAMP}
  - id: mill_milling
    label: Milling
    controller: mill
    action: {device: mill, command: MILL, params: {program: O3001}}
transitions:
  - {id: lathe_start, in: [lathe_idle], out: [lathe_turning], permissive: [lathe.raw_part], controller: lathe}
  - {id: lathe_offer, in: [lathe_turning], out: [lathe_offering], controller: lathe}
  - {id: lathe_release, label: Mill has clamped, in: [lathe_offering], out: [lathe_unchucking], permissive: ["place:mill_clamping", "done:mill_clamping"], controller: lathe}
  - {id: lathe_released, in: [lathe_unchucking], out: [lathe_handed_over], controller: lathe}
  - {id: lathe_resume, label: Mill has taken the part, in: [lathe_handed_over], out: [lathe_idle], inhibitive: ["place:mill_clamping"], controller: lathe}
  - {id: mill_accept, label: Lathe offers a part, in: [mill_idle], out: [mill_clamping], permissive: ["place:lathe_offering"], controller: mill}
  - {id: mill_take, label: Lathe has let go, in: [mill_clamping], out: [mill_milling], inhibitive: ["place:lathe_offering", "place:lathe_unchucking"], controller: mill}
  - {id: mill_done, in: [mill_milling], out: [mill_idle], controller: mill}
