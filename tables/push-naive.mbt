# push-naive.mbt: the naive baseline for push_box (docs/push.md): drive at the box, then on
# towards the target, without first getting behind it. Same monitors and actions as push.mbt.
monitor AT_TARGET = BOX_TARGET_GAP < 220 for 200ms
monitor KNOW_BOTH = BOX_KNOWN & TARGET_KNOWN

DONE 200 1 AT_TARGET ; the box is at the target and in view: report success
PUSH 100 1 KNOW_BOTH BOX_SEEN ; drive into the box, steering towards the target
FACE_BOX 80 1 KNOW_BOTH !BOX_SEEN ; turn back to the box
SEARCH 50 1 !KNOW_BOTH !LOOKED_AROUND ; turn on the spot and look
WANDER 50 1 !KNOW_BOTH LOOKED_AROUND ; move on and look again
