# push-naive.mbt: the naive baseline for push_box (docs/push.md): drive at the box, then on
# towards the target, without first getting behind it. Same monitors and actions as push.mbt.
monitor AT_TARGET = BOX_TARGET_DISTANCE < 200
monitor KNOW_BOTH = BOX_KNOWN & TARGET_KNOWN
monitor LOOKED = !KNOW_BOTH for 8s

DONE 200 1 AT_TARGET BOX_SEEN ; the box is at the target and in view: report success
PUSH 100 1 KNOW_BOTH BOX_SEEN ; drive into the box, steering towards the target
FACE_BOX 80 1 KNOW_BOTH !BOX_SEEN ; turn back to the box
SEARCH 50 1 !KNOW_BOTH !LOOKED ; turn on the spot and look
WANDER 50 1 !KNOW_BOTH LOOKED ; move on and look again
