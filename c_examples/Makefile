# Builds the examples against an installed kdrt, found by pkg-config:
#
#   ./install --prefix DIR
#   PKG_CONFIG_PATH=DIR/lib/pkgconfig make -C c_examples        (links libkdrt.so)
#   PKG_CONFIG_PATH=DIR/lib/pkgconfig make -C c_examples STATIC=1   (links libkdrt.a)
CFLAGS ?= -O2
CFLAGS += -std=c99 -Wall -Wextra -Werror $(shell pkg-config --cflags kdrt)
ifdef STATIC
# The archive itself, then what it needs (the .pc file's Libs.private).
LDLIBS += $(shell pkg-config --variable=libdir kdrt)/libkdrt.a $(filter-out -lkdrt,$(shell pkg-config --static --libs-only-l kdrt))
else
LDLIBS += $(shell pkg-config --libs kdrt) -lm
endif

all: minimal render

minimal: minimal.c

# render.c traces tiles on POSIX threads.
render: render.c
render: LDLIBS += -lpthread

clean:
	rm -f minimal render

.PHONY: all clean
