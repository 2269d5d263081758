#!/usr/bin/env bash
# Renders the pictures of docs/tutorial.md into docs/img/ (run from the repository root with
# rgc on the PATH; an argument names another output folder). Each one-segment design holds
# both leg hinges at +0.8 rad (hold.json) for 2 s.
set -euo pipefail
out=${1:-docs/img}  # the folder the pictures go to
work=$(mktemp -d)
for joint in roll_leg swing_leg lift_leg lift_leg_forward; do
  rgc derive docs/tutorial/crawler.rg --rules make_robot,end_tail,body_with_legs,make_shin,$joint \
    -o "$work/$joint.json"
  rgc render "$work/$joint.json" -o "$work/$joint.png" \
    --video "$out/tutorial-$joint.gif" --controls docs/tutorial/hold.json \
    --width 320 --height 240 --fps 10
done
rgc derive docs/tutorial/crawler.rg -o "$work/hexapod.json" --rules \
  make_robot,append_body,append_body,end_tail,body_with_legs,make_shin,lift_leg_forward,body_with_legs,make_shin,lift_leg_forward,body_with_legs,make_shin,lift_leg_forward,bend_body_joint,bend_body_joint
rgc render "$work/hexapod.json" -o "$out/tutorial-hexapod.png" --width 480 --height 320
rm -r "$work"
