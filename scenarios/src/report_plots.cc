#include "motron/scenarios/report.h"
