# Builds the example loop around one exported gait with nothing but a C compiler:
#   make DIR=../../outputs/paper-fig1c GAIT=walk_F100
CC ?= cc
CFLAGS ?= -std=c99 -O2 -Wall -Wextra -pedantic
DIR ?= ../../outputs/paper-fig1c
GAIT ?= walk_F100
ID = $(shell printf '%s' '$(GAIT)' | tr -c 'A-Za-z0-9_' '_')

loop: loop.c ../gaitctl.c ../gaitctl.h $(DIR)/$(GAIT)_ctl.h
	$(CC) $(CFLAGS) -I.. -I$(DIR) -DGAITCTL_HEADER='"$(GAIT)_ctl.h"' -DGAITCTL_GAIT=gaitctl_$(ID) \
	  -o $@ loop.c ../gaitctl.c -lm

clean:
	rm -f loop
.PHONY: clean
