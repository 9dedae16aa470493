// Fixture: a public header must not include SUNDIALS.
#include <cvode/cvode.h>
