# fixture: comments only, no mapping
