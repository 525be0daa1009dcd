"""A class on one server: JupyterHub, real Unix accounts and nbgrader's exchange.

* :mod:`.settings` -- the class's settings file and the folders it names;
* :mod:`.accounts` -- Unix accounts and the ownership of the course's folders;
* :mod:`.config` -- the JupyterHub configuration generated from the settings;
* :mod:`.exchange` -- the exchange folder, releasing assignments and feedback to it;
* :mod:`.collect` -- submissions out of the exchange, attributed to the Unix owner;
* :mod:`.roster` -- the roster CSV: Unix users, hub users and groups, gradebook students;
* :mod:`.commands` -- the ``dyncourse hub`` and ``dyncourse collect`` sub-commands.
"""
