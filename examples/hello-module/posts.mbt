# posts.mbt: hello-module's table. Visit the posts in order (hello.cc has the monitors it reads:
# NEXT_BEARING, deg, NaN while the next post is not in view; PSD_FRONT, mm).
monitor SEEN = abs(NEXT_BEARING) <= 180          ; the next post is in view
monitor AHEAD = abs(NEXT_BEARING) < 6             ; and straight ahead
monitor CLOSE = PSD_FRONT < 100                   ; something right in front
monitor AT_POST = AHEAD & CLOSE for 200ms         ; touching the next post
monitor BLOCKED = CLOSE & !AHEAD for 500ms        ; touching something else

TOUCH 100 1 AT_POST ; at the post: count it
AVOID 90 1 BLOCKED ; a wall or another post in the way: back off
GO 50 1 AHEAD !CLOSE ; drive at it
FACE 50 1 SEEN !AHEAD ; turn to it
SEARCH 10 1 !SEEN ; look around for it
